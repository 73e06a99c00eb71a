
add_executable(headkit_host_tests
  test_aiming.cpp
  test_camera.cpp
  test_clock_sync.cpp
  test_fixed_point_bridge.cpp
  test_fixed_types.cpp
  test_gaze_hold.cpp
  test_gaze_jacobian.cpp
  test_head_geometry.cpp
  test_device_errors.cpp
  test_device_text.cpp
  test_protocol_endpoint.cpp
  test_protocol_framing.cpp
  test_protocol_link.cpp
  test_protocol_messages.cpp
  test_protocol_units.cpp
  test_puma.cpp
  test_rigid.cpp
  test_robot_state.cpp
  test_stereo.cpp
  test_stream_rate_governor.cpp
  test_svg_plot.cpp
  test_trajectory.cpp
  test_val_location.cpp)
# svg_plot: the tuning plot writer, from tools/headkit.
target_link_libraries(headkit_host_tests PRIVATE headkit::host headkit::protocol headkit::firmware headkit_servo_tools
                      GTest::gtest_main)
headkit_strict(headkit_host_tests)
gtest_discover_tests(headkit_host_tests DISCOVERY_TIMEOUT 60)
