# SPDX-License-Identifier: MIT
# Benchmarks: not pass/fail. OpenCV (libopencv-calib3d-dev) is optional and only used here,
# as the yardstick for projection and triangulation.
find_package(benchmark REQUIRED)
# Debian's libopencv-calib3d-dev ships headers and libraries but no OpenCVConfig.cmake
# (that comes with the much larger libopencv-dev), so look for the pieces directly.
find_path(HEADKIT_OPENCV_INCLUDE_DIR opencv2/calib3d.hpp PATH_SUFFIXES opencv4)
find_library(HEADKIT_OPENCV_CORE opencv_core)
find_library(HEADKIT_OPENCV_CALIB3D opencv_calib3d)
if(HEADKIT_OPENCV_INCLUDE_DIR AND HEADKIT_OPENCV_CORE AND HEADKIT_OPENCV_CALIB3D)
  set(OpenCV_FOUND ON)
  set(OpenCV_INCLUDE_DIRS ${HEADKIT_OPENCV_INCLUDE_DIR})
  set(OpenCV_LIBS ${HEADKIT_OPENCV_CALIB3D} ${HEADKIT_OPENCV_CORE})
endif()

add_executable(headkit_bench_host bench_host.cpp)
target_link_libraries(headkit_bench_host PRIVATE headkit::host benchmark::benchmark)
if(OpenCV_FOUND)
  target_compile_definitions(headkit_bench_host PRIVATE HEADKIT_HAVE_OPENCV)
  target_include_directories(headkit_bench_host SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(headkit_bench_host PRIVATE ${OpenCV_LIBS})
  message(STATUS "headkit: benchmarks compare against OpenCV (${HEADKIT_OPENCV_CALIB3D})")
endif()
headkit_strict(headkit_bench_host)

add_executable(headkit_bench_protocol bench_protocol.cpp)
target_link_libraries(headkit_bench_protocol PRIVATE headkit::protocol benchmark::benchmark)
headkit_strict(headkit_bench_protocol)
