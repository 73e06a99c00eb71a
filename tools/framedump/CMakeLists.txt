# SPDX-License-Identifier: MIT
add_executable(headkit_framedump main.cpp)
set_target_properties(headkit_framedump PROPERTIES OUTPUT_NAME headkit-framedump)
target_link_libraries(headkit_framedump PRIVATE headkit::host)
headkit_strict(headkit_framedump)
install(TARGETS headkit_framedump RUNTIME DESTINATION bin)
