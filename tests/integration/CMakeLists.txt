# SPDX-License-Identifier: MIT
add_executable(headkit_integration_tests test_session_pty.cpp test_session_faulty_link.cpp test_session_answers.cpp
                                         test_lost_target.cpp test_head_client_lateness.cpp test_firmware_update.cpp)
target_include_directories(headkit_integration_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_link_libraries(headkit_integration_tests PRIVATE headkit::host headkit::protocol headkit_sim GTest::gtest_main util)
headkit_strict(headkit_integration_tests)
gtest_discover_tests(headkit_integration_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

# Against the firmware in other processes: headkit-sim, and the Cortex-M4 image under QEMU
# (HEADKIT_QEMU_IMAGE, set in the top-level CMakeLists.txt: the arm-cortex-m4 preset's image).
add_executable(headkit_device_tests test_head_devices.cpp test_vision_session.cpp test_noisy_link.cpp
                                    test_config_devices.cpp test_head_geometry.cpp)
target_include_directories(headkit_device_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_link_libraries(headkit_device_tests PRIVATE headkit::host headkit_device_process headkit_vision_session
                      GTest::gtest_main)
add_dependencies(headkit_device_tests headkit-sim headkit-val-sim)
# The simulated cameras on the devices, where headkit::vision is built (OpenCV present).
if(TARGET headkit_vision)
  target_sources(headkit_device_tests PRIVATE test_camera_devices.cpp)
  target_link_libraries(headkit_device_tests PRIVATE headkit::vision)
endif()
# Where the devices are (environment variables of the same names override them).
target_compile_definitions(headkit_device_tests PRIVATE HEADKIT_SIM_DEFAULT="$<TARGET_FILE:headkit-sim>"
  HEADKIT_VAL_SIM_DEFAULT="$<TARGET_FILE:headkit-val-sim>"
  HEADKIT_QEMU_HEAD_DEFAULT="${PROJECT_SOURCE_DIR}/tools/qemu-head.sh" HEADKIT_QEMU_IMAGE_DEFAULT="${HEADKIT_QEMU_IMAGE}")
headkit_strict(headkit_device_tests)
gtest_discover_tests(headkit_device_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
