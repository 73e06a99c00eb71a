# SPDX-License-Identifier: MIT
# Installs headkitConfig.cmake (find_package(headkit) -> headkit::host, and headkit::vision
# as the component `vision`) and headkit.pc.
include(CMakePackageConfigHelpers)
include(GNUInstallDirs)

# headkit::vision (the cameras and the visual loop) where it was built: find_package(headkit
# COMPONENTS vision). Its OpenCV libraries go in as the absolute paths this build found.
set(HEADKIT_EXPORTED headkit_host headkit_shared headkit_protocol)
if(TARGET headkit_vision)
  list(APPEND HEADKIT_EXPORTED headkit_vision headkit_opencv_vision)
  set_target_properties(headkit_opencv_vision PROPERTIES EXPORT_NAME opencv_vision)  # headkit::opencv_vision
endif()
install(TARGETS ${HEADKIT_EXPORTED} EXPORT headkitTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT headkitTargets NAMESPACE headkit:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/headkit)

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/headkitConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/headkitConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/headkit)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/headkitConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/headkitConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/headkitConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/headkit)

# libheadkit.a carries the device client's references to libserialport and the camera
# files' to yaml-cpp but not the libraries, and `pkg-config --libs` (without --static)
# leaves out everything private: a static libheadkit must list them among its public
# requirements, or every program that opens a HeadClient or reads a camera file fails to
# link. A shared libheadkit carries the dependencies itself.
get_target_property(HEADKIT_HOST_TYPE headkit_host TYPE)
if(HEADKIT_HOST_TYPE STREQUAL "STATIC_LIBRARY")
  set(HEADKIT_PC_REQUIRES "eigen3 libserialport yaml-cpp")
  set(HEADKIT_PC_REQUIRES_PRIVATE "")
else()
  set(HEADKIT_PC_REQUIRES "eigen3")
  set(HEADKIT_PC_REQUIRES_PRIVATE "libserialport yaml-cpp")
endif()
configure_file(${CMAKE_CURRENT_LIST_DIR}/headkit.pc.in ${CMAKE_CURRENT_BINARY_DIR}/headkit.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/headkit.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
