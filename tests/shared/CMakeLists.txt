# SPDX-License-Identifier: MIT
# shared/ alone: its tests link nothing of the project but headkit::shared.
add_executable(headkit_shared_tests test_fixed_types.cpp test_drive_model.cpp)
target_include_directories(headkit_shared_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_link_libraries(headkit_shared_tests PRIVATE headkit::shared GTest::gtest_main)
headkit_strict(headkit_shared_tests)
gtest_discover_tests(headkit_shared_tests DISCOVERY_TIMEOUT 60)
