# firmware/: the portable control core (servo loops, trajectories, supervisor, commands)
# against a small board interface. So far: the trajectory generator (issue 5 builds the rest).
add_library(headkit_firmware STATIC src/trajectory.cpp)
add_library(headkit::firmware ALIAS headkit_firmware)
target_include_directories(headkit_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(headkit_firmware PUBLIC headkit_shared headkit_protocol)
target_compile_options(headkit_firmware PRIVATE -ffreestanding -fno-exceptions -fno-rtti)
headkit_strict(headkit_firmware)
