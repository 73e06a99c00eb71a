# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.22)
project(headkit_tracking LANGUAGES CXX)
find_package(headkit 0.6 REQUIRED COMPONENTS vision)
add_executable(tracking main.cpp)
target_link_libraries(tracking PRIVATE headkit::vision)
