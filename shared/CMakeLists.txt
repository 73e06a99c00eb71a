# SPDX-License-Identifier: MIT
# shared/: freestanding C++17 used by the firmware and the host alike: fixed-point types,
# binary angles, integer sin/cos/atan2/asin/sqrt/reciprocal, the head's geometry, encoder
# conversions. No heap, exceptions, RTTI, libm, Eigen or OS.
headkit_freestanding_library(headkit_shared src/head_fixed.cpp src/time_optimal.cpp src/freestanding_check.cpp)
add_library(headkit::shared ALIAS headkit_shared)

# The one version, as a header: headkit/shared/version.hpp.
set(HEADKIT_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/generated/include)
configure_file(version/version.hpp.in ${HEADKIT_GENERATED_INCLUDE}/headkit/shared/version.hpp @ONLY)
target_include_directories(headkit_shared PUBLIC $<BUILD_INTERFACE:${HEADKIT_GENERATED_INCLUDE}>)

install(DIRECTORY include/ DESTINATION include)
install(FILES ${HEADKIT_GENERATED_INCLUDE}/headkit/shared/version.hpp DESTINATION include/headkit/shared)
