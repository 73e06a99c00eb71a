# SPDX-License-Identifier: MIT
# Benchmarks: not pass/fail. OpenCV's calib3d, when present (cmake/HeadkitOpenCV.cmake), is
# the yardstick for projection and triangulation speed.
find_package(benchmark REQUIRED)
include(HeadkitOpenCV)

add_executable(headkit_bench_host bench_host.cpp)
target_link_libraries(headkit_bench_host PRIVATE headkit::host benchmark::benchmark)
if(OpenCV_FOUND)
  target_link_libraries(headkit_bench_host PRIVATE headkit_opencv)
endif()
headkit_strict(headkit_bench_host)

add_executable(headkit_bench_protocol bench_protocol.cpp)
target_link_libraries(headkit_bench_protocol PRIVATE headkit::protocol benchmark::benchmark)
headkit_strict(headkit_bench_protocol)

# The simulated cameras: a 512 x 512 pair against a camera's frame time (33.3 ms at
# 30 Hz, 16.7 ms at 60 Hz), on one core.
if(TARGET headkit_vision)
  add_executable(headkit_bench_vision bench_vision.cpp)
  target_link_libraries(headkit_bench_vision PRIVATE headkit::vision benchmark::benchmark)
  headkit_strict(headkit_bench_vision)
endif()
