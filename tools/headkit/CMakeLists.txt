# SPDX-License-Identifier: MIT
# The `headkit` command line. CLI11 parses arguments (subcommands, typed positionals,
# negative numbers, --help everywhere); nlohmann-json writes the --json contract.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Starting a simulated head (headkit-sim, or the QEMU image): the CLI and the device
# integration tests share it.
add_library(headkit_device_process STATIC device_process.cpp)
target_include_directories(headkit_device_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(headkit_device_process PUBLIC headkit::host)
headkit_strict(headkit_device_process)

# The main job's vision session (fixations, gaze held while the arm sways, stereo): the
# CLI's `session` and the tests that hold it to its figures share it.
add_library(headkit_vision_session STATIC vision_session.cpp orbit_session.cpp)
target_include_directories(headkit_vision_session PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(headkit_vision_session PUBLIC headkit::host)
headkit_strict(headkit_vision_session)

# Measuring the servo over the protocol (bench servo, tune): the CLI and its tests share
# it. The figures compare with the time-optimal bound and the tuning rule of the drive
# model the head reports (shared/drive_model.hpp through host/drive_model.hpp).
add_library(headkit_servo_tools STATIC servo_bench.cpp axis_tuning.cpp svg_plot.cpp)
target_include_directories(headkit_servo_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(headkit_servo_tools PUBLIC headkit::host)
headkit_strict(headkit_servo_tools)

# One file a command (commands/), and what several share: the options they parse alike
# (options.cpp), the results and head reports they print alike, the head they talk to.
if(HEADKIT_BUILD_CLI)
  set(headkit_command_sources commands/bench_servo.cpp commands/campos.cpp commands/campos_angles.cpp
      commands/commands.cpp commands/demo.cpp commands/disable.cpp commands/enable.cpp commands/home.cpp commands/fixate.cpp
      commands/fk.cpp commands/ik.cpp commands/flange.cpp commands/flash.cpp commands/loc2tool.cpp commands/look.cpp
      commands/move.cpp commands/ports.cpp commands/project.cpp commands/session.cpp commands/status.cpp
      commands/stereo.cpp commands/stop.cpp commands/telemetry.cpp commands/tool2loc.cpp commands/track.cpp
      commands/tune.cpp commands/urdf.cpp commands/bringup.cpp commands/config.cpp commands/config_show.cpp commands/config_get.cpp
      commands/config_set.cpp commands/config_save.cpp commands/config_erase.cpp commands/config_export.cpp
      commands/config_import.cpp commands/config_push_geometry.cpp commands/calibrate.cpp commands/arm.cpp commands/orbit.cpp)
  add_executable(headkit_cli main.cpp output.cpp options.cpp results.cpp default_limits.cpp head_link.cpp
                 head_report.cpp motor_command.cpp config_view.cpp host_geometry.cpp simulated_world.cpp arm_link.cpp
                 ${headkit_command_sources})
  target_include_directories(headkit_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(headkit_cli PROPERTIES OUTPUT_NAME headkit)
  add_dependencies(headkit_cli headkit-val-sim)  # --arm-sim starts it
  target_link_libraries(headkit_cli PRIVATE headkit::host headkit_device_process headkit_vision_session headkit_servo_tools
                        CLI11::CLI11 nlohmann_json::nlohmann_json)
  # `watch` needs the cameras (headkit::vision, on OpenCV): built where they are.
  if(TARGET headkit_vision)
    target_sources(headkit_cli PRIVATE commands/watch.cpp watch_session.cpp)
    target_link_libraries(headkit_cli PRIVATE headkit::vision)
    target_compile_definitions(headkit_cli PRIVATE HEADKIT_CLI_HAS_WATCH)
  endif()
  headkit_strict(headkit_cli)
  install(TARGETS headkit_cli RUNTIME DESTINATION bin)
endif()
