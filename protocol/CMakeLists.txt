# protocol/: the portable frame codec (COBS, CRC-32C, header) used by the firmware, the
# simulator and the host alike. Freestanding: no heap, exceptions or OS. Messages, the
# schema and the reliability layer are still to come (issue 4).
add_library(headkit_protocol STATIC src/cobs.cpp src/frame.cpp src/schema_check.cpp)
add_library(headkit::protocol ALIAS headkit_protocol)
target_include_directories(headkit_protocol PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(headkit_protocol PUBLIC cxx_std_17)
target_compile_options(headkit_protocol PRIVATE -ffreestanding -fno-exceptions -fno-rtti)
if(NOT CMAKE_CROSSCOMPILING)
  set_target_properties(headkit_protocol PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
headkit_strict(headkit_protocol)

install(DIRECTORY include/ DESTINATION include)

add_library(headkit_protocol_freestanding_check OBJECT src/endpoint_check.cpp)
target_link_libraries(headkit_protocol_freestanding_check PRIVATE headkit_protocol)
target_compile_options(headkit_protocol_freestanding_check PRIVATE -ffreestanding -fno-exceptions -fno-rtti)
headkit_strict(headkit_protocol_freestanding_check)
