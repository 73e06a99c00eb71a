# SPDX-License-Identifier: MIT
# Debian's arm-none-eabi-gcc (gcc-arm-none-eabi + libnewlib + libstdc++-arm-none-eabi-newlib).
# HEADKIT_ARM_CPU picks the core: cortex-m4 (default, with FPU), cortex-m3, cortex-m0plus.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(HEADKIT_ARM_CPU "cortex-m4" CACHE STRING "Cortex-M core to build for")
if(HEADKIT_ARM_CPU STREQUAL "cortex-m4")
  set(_headkit_arm_flags "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
else()
  set(_headkit_arm_flags "-mcpu=${HEADKIT_ARM_CPU} -mthumb -mfloat-abi=soft")
endif()
set(CMAKE_C_FLAGS_INIT "${_headkit_arm_flags} -ffunction-sections -fdata-sections")
# -Wno-psabi: GCC notes an ABI change from 7.1 for small structs passed by value; every
# part of an image is built by this one compiler, so the note says nothing useful.
set(CMAKE_CXX_FLAGS_INIT "${_headkit_arm_flags} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -Wno-psabi")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,--gc-sections --specs=nano.specs")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
