# SPDX-License-Identifier: MIT
# The gearmotor plant model: freestanding, so the native simulator and the QEMU image run
# the same one.
headkit_freestanding_library(headkit_plant src/gearmotor_plant.cpp)
target_link_libraries(headkit_plant PUBLIC headkit_shared)
