add_executable(headkit_cli main.cpp)
