add_subdirectory(headkit)
add_subdirectory(framedump)
