# SPDX-License-Identifier: MIT
add_subdirectory(headkit)
add_subdirectory(framedump)
