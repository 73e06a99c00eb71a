# SPDX-License-Identifier: MIT
# OpenCV's calib3d, the yardstick the tests and benchmarks hold the camera model to
# (projectPoints, triangulatePoints, FileStorage). Debian's libopencv-calib3d-dev ships
# headers and libraries but no OpenCVConfig.cmake (that comes with the much larger
# libopencv-dev), so look for the pieces directly. Defines the INTERFACE target
# headkit_opencv and OpenCV_FOUND; tools/install-deps.sh installs it.
# Looked for once per configure; every later include (each CMakeLists.txt that needs it
# includes it) sets the same two variables in its own directory's scope from the targets.
get_property(headkit_opencv_looked GLOBAL PROPERTY HEADKIT_OPENCV_LOOKED)
if(headkit_opencv_looked)
  if(TARGET headkit_opencv)
    set(OpenCV_FOUND ON)
  else()
    set(OpenCV_FOUND OFF)
  endif()
  if(TARGET headkit_opencv_vision)
    set(HEADKIT_OPENCV_VISION_FOUND ON)
  else()
    set(HEADKIT_OPENCV_VISION_FOUND OFF)
  endif()
  return()
endif()
set_property(GLOBAL PROPERTY HEADKIT_OPENCV_LOOKED TRUE)
find_path(HEADKIT_OPENCV_INCLUDE_DIR opencv2/calib3d.hpp PATH_SUFFIXES opencv4)
find_library(HEADKIT_OPENCV_CORE opencv_core)
find_library(HEADKIT_OPENCV_CALIB3D opencv_calib3d)
if(HEADKIT_OPENCV_INCLUDE_DIR AND HEADKIT_OPENCV_CORE AND HEADKIT_OPENCV_CALIB3D)
  set(OpenCV_FOUND ON)
  add_library(headkit_opencv INTERFACE)
  target_include_directories(headkit_opencv SYSTEM INTERFACE ${HEADKIT_OPENCV_INCLUDE_DIR})
  target_link_libraries(headkit_opencv INTERFACE ${HEADKIT_OPENCV_CALIB3D} ${HEADKIT_OPENCV_CORE})
  target_compile_definitions(headkit_opencv INTERFACE HEADKIT_HAVE_OPENCV)
  message(STATUS "headkit: tests compare against OpenCV (${HEADKIT_OPENCV_CALIB3D})")
else()
  set(OpenCV_FOUND OFF)
endif()

# The vision library's part of OpenCV (host/vision: blob detection, VideoCapture, image
# files): imgproc, videoio and imgcodecs, from libopencv-{imgproc,videoio,imgcodecs}-dev.
# Defines headkit_opencv_vision and HEADKIT_OPENCV_VISION_FOUND.
find_library(HEADKIT_OPENCV_IMGPROC opencv_imgproc)
find_library(HEADKIT_OPENCV_VIDEOIO opencv_videoio)
find_library(HEADKIT_OPENCV_IMGCODECS opencv_imgcodecs)
find_path(HEADKIT_OPENCV_VIDEOIO_INCLUDE_DIR opencv2/videoio.hpp PATH_SUFFIXES opencv4)
if(HEADKIT_OPENCV_VIDEOIO_INCLUDE_DIR AND HEADKIT_OPENCV_CORE AND HEADKIT_OPENCV_IMGPROC AND HEADKIT_OPENCV_VIDEOIO
   AND HEADKIT_OPENCV_IMGCODECS)
  set(HEADKIT_OPENCV_VISION_FOUND ON)
  add_library(headkit_opencv_vision INTERFACE)
  target_include_directories(headkit_opencv_vision SYSTEM INTERFACE ${HEADKIT_OPENCV_VIDEOIO_INCLUDE_DIR})
  target_link_libraries(headkit_opencv_vision INTERFACE ${HEADKIT_OPENCV_VIDEOIO} ${HEADKIT_OPENCV_IMGCODECS}
                        ${HEADKIT_OPENCV_IMGPROC} ${HEADKIT_OPENCV_CORE})
else()
  set(HEADKIT_OPENCV_VISION_FOUND OFF)
endif()
