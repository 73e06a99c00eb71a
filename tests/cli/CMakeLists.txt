# SPDX-License-Identifier: MIT
find_package(nlohmann_json 3 REQUIRED)
# The CLI as a user runs it, and the tools' own pieces (svg_plot, the tuning plot writer).
add_executable(headkit_cli_tests test_cli.cpp test_cli_camera.cpp test_cli_tool.cpp test_cli_ik.cpp test_cli_output.cpp
               test_svg_plot.cpp test_cli_arm.cpp)
# GCC 12 warns maybe-uninitialized inside libstdc++'s <regex> (its std::function states) at
# -O1 with the sanitizers (the asan preset): a false positive in the library's code, not ours.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(test_cli_output.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
target_include_directories(headkit_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit ${PROJECT_SOURCE_DIR}/tests/common)
target_link_libraries(headkit_cli_tests PRIVATE headkit::host headkit_servo_tools headkit_device_process GTest::gtest_main
                      nlohmann_json::nlohmann_json)
target_compile_definitions(headkit_cli_tests PRIVATE HEADKIT_CLI_PATH="$<TARGET_FILE:headkit_cli>"
  HEADKIT_VAL_SIM_PATH="$<TARGET_FILE:headkit-val-sim>")
add_dependencies(headkit_cli_tests headkit_cli headkit-val-sim)
headkit_strict(headkit_cli_tests)
gtest_discover_tests(headkit_cli_tests DISCOVERY_TIMEOUT 60)

# The device commands against headkit-sim.
add_executable(headkit_cli_device_tests test_cli_device.cpp test_cli_config.cpp test_cli_geometry.cpp test_cli_flash.cpp
               test_cli_calibrate.cpp)
target_link_libraries(headkit_cli_device_tests PRIVATE headkit_device_process headkit_nor_flash GTest::gtest_main
                      nlohmann_json::nlohmann_json)
target_compile_definitions(headkit_cli_device_tests PRIVATE HEADKIT_CLI_PATH="$<TARGET_FILE:headkit_cli>"
  HEADKIT_SIM_DEFAULT="$<TARGET_FILE:headkit-sim>")
add_dependencies(headkit_cli_device_tests headkit_cli headkit-sim)
headkit_strict(headkit_cli_device_tests)
# Each starts headkit-sim in real time and holds it to timing figures (gaze within 2 px,
# settle times, an identified inertia): alone, as the device tests run, not beside a
# compile or another simulator (CI once saw 2.2 px so, under ASan on 2 cores).
gtest_discover_tests(headkit_cli_device_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60 RUN_SERIAL TRUE)

# `headkit watch` against headkit-sim (real time, alone, as the device tests), where the
# CLI has it (headkit::vision built).
if(TARGET headkit_vision)
  add_executable(headkit_cli_watch_tests test_cli_watch.cpp)
  target_include_directories(headkit_cli_watch_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  target_link_libraries(headkit_cli_watch_tests PRIVATE headkit::host GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(headkit_cli_watch_tests PRIVATE HEADKIT_CLI_PATH="$<TARGET_FILE:headkit_cli>"
    HEADKIT_SIM_DEFAULT="$<TARGET_FILE:headkit-sim>")
  add_dependencies(headkit_cli_watch_tests headkit_cli headkit-sim)
  headkit_strict(headkit_cli_watch_tests)
  gtest_discover_tests(headkit_cli_watch_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
endif()

# `headkit urdf` through the CLI, where urdfdom is installed (tools/test.sh insists).
include(HeadkitUrdf)
if(HEADKIT_URDF_YARDSTICK_FOUND)
  add_executable(headkit_cli_urdf_tests test_cli_urdf.cpp)
  target_link_libraries(headkit_cli_urdf_tests PRIVATE headkit::host headkit_urdf_yardstick GTest::gtest_main
                        nlohmann_json::nlohmann_json)
  target_compile_definitions(headkit_cli_urdf_tests PRIVATE HEADKIT_CLI_PATH="$<TARGET_FILE:headkit_cli>")
  add_dependencies(headkit_cli_urdf_tests headkit_cli)
  headkit_strict(headkit_cli_urdf_tests)
  gtest_discover_tests(headkit_cli_urdf_tests DISCOVERY_TIMEOUT 60)
endif()
