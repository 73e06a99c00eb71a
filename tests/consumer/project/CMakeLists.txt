# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.22)
project(headkit_consumer LANGUAGES CXX)
find_package(headkit 0.6 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE headkit::host)
