# SPDX-License-Identifier: MIT
# protocol/: the portable frame codec (COBS, CRC-32C, header), the message schema, the
# reliability rules and the firmware endpoint, used by the firmware, the simulator and
# the host alike. Freestanding: no heap, exceptions or OS.
headkit_freestanding_library(headkit_protocol src/cobs.cpp src/frame.cpp src/schema_check.cpp)
add_library(headkit::protocol ALIAS headkit_protocol)

install(DIRECTORY include/ DESTINATION include)

add_library(headkit_protocol_freestanding_check OBJECT src/endpoint_check.cpp)
target_link_libraries(headkit_protocol_freestanding_check PRIVATE headkit_protocol)
target_compile_options(headkit_protocol_freestanding_check PRIVATE -ffreestanding -fno-exceptions -fno-rtti)
headkit_strict(headkit_protocol_freestanding_check)
