# boards/: one folder per board. qemu-an386 (Cortex-M4F under QEMU) builds in the ARM
# cross build; the simulator and the real MCU arrive with the firmware (issue 5).
if(CMAKE_CROSSCOMPILING AND HEADKIT_ARM_CPU STREQUAL "cortex-m4")
  add_subdirectory(qemu-an386)
endif()
