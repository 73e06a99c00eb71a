# shared/: freestanding C++17 used by the firmware and the host alike: fixed-point types,
# binary angles, integer sin/cos/atan2/asin/sqrt/reciprocal, the head's geometry, encoder
# conversions. No heap, exceptions, RTTI, libm, Eigen or OS.
headkit_freestanding_library(headkit_shared src/head_fixed.cpp src/freestanding_check.cpp)
add_library(headkit::shared ALIAS headkit_shared)

install(DIRECTORY include/ DESTINATION include)
