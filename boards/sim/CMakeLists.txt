# SPDX-License-Identifier: MIT
# The native simulator: the firmware core against three plant models, as a library (tests,
# the servo benchmark) and as headkit-sim (real time, serving the protocol on a pty).
add_library(headkit_sim STATIC src/simulated_head.cpp)
target_include_directories(headkit_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(headkit_sim PUBLIC headkit_firmware headkit_plant)
headkit_strict(headkit_sim)

add_executable(headkit-sim src/main.cpp)
target_link_libraries(headkit-sim PRIVATE headkit_sim util)
headkit_strict(headkit-sim)
install(TARGETS headkit-sim RUNTIME DESTINATION bin)
