# SPDX-License-Identifier: MIT
# host/vision: the scene renderer against the camera model, the blob detector, the
# simulated cameras' timing on a test clock, and real-camera input through a video file.
add_executable(headkit_vision_tests test_head_track.cpp test_view_renderer.cpp test_simulated_cameras.cpp
               test_video_cameras.cpp test_gaze_loop.cpp test_gaze_controller.cpp)
target_include_directories(headkit_vision_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_link_libraries(headkit_vision_tests PRIVATE headkit::vision GTest::gtest_main)
headkit_strict(headkit_vision_tests)
gtest_discover_tests(headkit_vision_tests DISCOVERY_TIMEOUT 60)
