# SPDX-License-Identifier: MIT
# host/: the host library on Eigen. Linked into vision programs as headkit::host.

add_library(headkit_host
  src/aiming.cpp
  src/arm/arm_motion.cpp
  src/arm/flange_track.cpp
  src/arm/orbit.cpp
  src/arm/val_flange_feed.cpp
  src/arm/val_arm.cpp
  src/arm/val_terminal.cpp
  src/atomic_file.cpp
  src/calibration_target.cpp
  src/camera.cpp
  src/camera_file.cpp
  src/lens_distortion.cpp
  src/device/clock_sync.cpp
  src/device/session.cpp
  src/device/config_keys.cpp
  src/device/geometry_check.cpp
  src/device/late_target_watch.cpp
  src/device/stream_rate_governor.cpp
  src/device/governed_stream.cpp
  src/device/gaze_hold.cpp
  src/device/head_client.cpp
  src/device/head_client_geometry.cpp
  src/device/head_track.cpp
  src/device/bring_up.cpp
  src/device/boot_client.cpp
  src/device/firmware_image.cpp
  src/device/firmware_update.cpp
  src/device/device_text.cpp
  src/device/frame_dump.cpp
  src/device/transport_serialport.cpp
  src/device/transport_termios.cpp
  src/fixed_point.cpp
  src/gaze_jacobian.cpp
  src/head_calibration.cpp
  src/head_geometry.cpp
  src/puma.cpp
  src/puma_ik.cpp
  src/rigid.cpp
  src/robot_state.cpp
  src/multiview.cpp
  src/stereo.cpp
  src/stereo_kernels.cpp
  src/urdf.cpp
  src/val_location.cpp)
add_library(headkit::host ALIAS headkit_host)
set_target_properties(headkit_host PROPERTIES EXPORT_NAME host OUTPUT_NAME headkit POSITION_INDEPENDENT_CODE ON)
target_include_directories(headkit_host PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSERIALPORT REQUIRED IMPORTED_TARGET libserialport)
find_package(Threads REQUIRED)
# Camera calibration files (camera_file.cpp): OpenCV's and ROS's YAML.
find_package(yaml-cpp REQUIRED)
target_link_libraries(headkit_host PUBLIC Eigen3::Eigen headkit_shared headkit_protocol Threads::Threads
                      PRIVATE PkgConfig::LIBSERIALPORT yaml-cpp)
target_compile_features(headkit_host PUBLIC cxx_std_17)
headkit_strict(headkit_host)

install(DIRECTORY include/ DESTINATION include)

# The stereo kernels vectorize across points through `omp simd` (no OpenMP runtime);
# sqrt without errno lets the Lindstrom correction vectorize too.
set_source_files_properties(src/stereo_kernels.cpp PROPERTIES COMPILE_OPTIONS "-fopenmp-simd;-fno-math-errno")

# host/vision: the cameras (simulated and real) and seeing, on OpenCV. A library of its
# own, headkit::vision, so that programs that only point the head need no OpenCV.
include(HeadkitOpenCV)
if(HEADKIT_OPENCV_VISION_FOUND)
  add_library(headkit_vision
    src/vision/blob_detector.cpp
    src/vision/gaze_controller.cpp
    src/vision/gaze_loop.cpp
    src/vision/host_clock.cpp
    src/vision/scene.cpp
    src/vision/simulated_cameras.cpp
    src/vision/video_cameras.cpp
    src/vision/view_renderer.cpp)
  add_library(headkit::vision ALIAS headkit_vision)
  set_target_properties(headkit_vision PROPERTIES EXPORT_NAME vision OUTPUT_NAME headkit_vision
                        POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(headkit_vision PUBLIC headkit_host headkit_opencv_vision)
  headkit_strict(headkit_vision)
  # The per-pixel loops of the renderer vectorize with float math free of errno.
  set_source_files_properties(src/vision/view_renderer.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
else()
  message(WARNING "headkit: OpenCV's imgproc/videoio/imgcodecs missing: no headkit::vision (tools/install-deps.sh)")
endif()
