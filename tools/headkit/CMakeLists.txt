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
add_library(headkit_vision_session STATIC vision_session.cpp)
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

add_executable(headkit_cli main.cpp output.cpp commands_kinematics.cpp commands_vision.cpp command_demo.cpp
               commands_device.cpp commands_stream.cpp command_flash.cpp command_session.cpp command_tune.cpp)
set_target_properties(headkit_cli PROPERTIES OUTPUT_NAME headkit)
target_link_libraries(headkit_cli PRIVATE headkit::host headkit_device_process headkit_vision_session headkit_servo_tools
                      CLI11::CLI11 nlohmann_json::nlohmann_json)
headkit_strict(headkit_cli)
install(TARGETS headkit_cli RUNTIME DESTINATION bin)
