# SPDX-License-Identifier: MIT
# Strict warnings for the project's own targets only (never for Eigen, GoogleTest, ...).
add_library(headkit_warnings INTERFACE)
target_compile_options(headkit_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Werror -Wshadow -Wconversion -Wno-sign-conversion)

function(headkit_strict target)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:headkit_warnings>)
endfunction()

# A library of the freestanding layers (shared/, protocol/): its include/ folder public,
# built with -ffreestanding -fno-exceptions -fno-rtti on every target (so a hosted-only
# construct fails the host build too), position-independent on the host, strict warnings.
function(headkit_freestanding_library target)
  add_library(${target} STATIC ${ARGN})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:include>)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_compile_options(${target} PRIVATE -ffreestanding -fno-exceptions -fno-rtti)
  if(NOT CMAKE_CROSSCOMPILING)
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
  headkit_strict(${target})
endfunction()
