# SPDX-License-Identifier: MIT
find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per layer, linking that layer only (shared, protocol, firmware, host); the
# integration, servo, CLI and golden suites are cross-layer.
add_subdirectory(shared)
add_subdirectory(protocol)
add_subdirectory(firmware)
add_subdirectory(unit)
add_subdirectory(arm)
if(TARGET headkit_vision)
  add_subdirectory(vision)
endif()
if(HEADKIT_BUILD_CLI)
  add_subdirectory(cli)
endif()
add_subdirectory(fixed_accuracy)
add_subdirectory(golden)
add_subdirectory(integration)
add_subdirectory(servo)
add_subdirectory(compile_fail)
add_subdirectory(consumer)
add_subdirectory(stm32)

# The dependency rule between the layers (docs/architecture.md), on every #include, and
# the check's own proof that it finds each kind of breach.
find_package(Python3 3.7 REQUIRED COMPONENTS Interpreter)
add_test(NAME layers.include_rule COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_layers.py
         ${PROJECT_SOURCE_DIR})
add_test(NAME layers.check_finds_breaches COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_layers.py
         --self-test)
# tools/add-spdx.sh, tools/check-spdx.sh and tools/check-format.sh on made-up repositories
# (the tree itself is checked by tools/test.sh).
add_test(NAME house.spdx_scripts COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/house/test_spdx_scripts.sh ${PROJECT_SOURCE_DIR})
add_test(NAME house.format_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/house/test_format_script.sh ${PROJECT_SOURCE_DIR})
if(TARGET headkit_python)
  add_subdirectory(python)
endif()
if(HEADKIT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
