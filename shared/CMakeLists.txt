# shared/: freestanding C++17 used by the firmware and the host alike.
add_library(headkit_shared INTERFACE)
add_library(headkit::shared ALIAS headkit_shared)
target_include_directories(headkit_shared INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(headkit_shared INTERFACE cxx_std_17)

# Proves on every build that shared/ compiles freestanding: no hosted library, no
# exceptions, no RTTI. Under the ARM preset this is the Cortex-M build of shared/.
add_library(headkit_shared_freestanding_check STATIC src/freestanding_check.cpp)
target_link_libraries(headkit_shared_freestanding_check PRIVATE headkit_shared)
target_compile_options(headkit_shared_freestanding_check PRIVATE
  -ffreestanding -fno-exceptions -fno-rtti)
headkit_strict(headkit_shared_freestanding_check)

install(DIRECTORY include/ DESTINATION include)
