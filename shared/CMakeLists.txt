# shared/: freestanding C++17 used by the firmware and the host alike: fixed-point types,
# binary angles, integer sin/cos/atan2/asin/sqrt/reciprocal, the head's geometry, encoder
# conversions. No heap, exceptions, RTTI, libm, Eigen or OS.
add_library(headkit_shared STATIC src/head_fixed.cpp src/freestanding_check.cpp)
add_library(headkit::shared ALIAS headkit_shared)
target_include_directories(headkit_shared PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(headkit_shared PUBLIC cxx_std_17)
# Built freestanding everywhere, so a hosted-only construct fails on the host build too.
target_compile_options(headkit_shared PRIVATE -ffreestanding -fno-exceptions -fno-rtti)
if(NOT CMAKE_CROSSCOMPILING)
  set_target_properties(headkit_shared PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
headkit_strict(headkit_shared)

install(DIRECTORY include/ DESTINATION include)
