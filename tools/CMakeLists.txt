add_subdirectory(headkit)
