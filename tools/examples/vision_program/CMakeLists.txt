# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.22)
project(headkit_vision_program LANGUAGES CXX)
find_package(headkit 0.6 REQUIRED)
add_executable(vision_program main.cpp)
target_link_libraries(vision_program PRIVATE headkit::host)
