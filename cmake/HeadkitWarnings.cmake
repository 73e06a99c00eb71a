# Strict warnings for the project's own targets only (never for Eigen, GoogleTest, ...).
add_library(headkit_warnings INTERFACE)
target_compile_options(headkit_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Werror -Wshadow -Wconversion -Wno-sign-conversion)

function(headkit_strict target)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:headkit_warnings>)
endfunction()
