# SPDX-License-Identifier: MIT
# Cortex-M4 cost images (qemu-an386): instructions per call under -icount, code size per
# probe. Run by tools/m4-cost.sh.
add_executable(headkit_m4_cost m4_cost.cpp probes.cpp)
target_include_directories(headkit_m4_cost PRIVATE ${PROJECT_SOURCE_DIR}/tests/golden)
target_link_libraries(headkit_m4_cost PRIVATE headkit_shared m)
target_compile_options(headkit_m4_cost PRIVATE -fno-math-errno)
headkit_strict(headkit_m4_cost)
headkit_qemu_an386_executable(headkit_m4_cost)

# `cmake --build --preset arm-cortex-m4 --target size_report`: arm-none-eabi-size of shared/ and the size
# of each function as linked in the cost image.
add_custom_target(size_report
  COMMAND bash ${PROJECT_SOURCE_DIR}/tools/arm-size-report.sh $<TARGET_FILE:headkit_shared> $<TARGET_FILE:headkit_m4_cost>
  DEPENDS headkit_m4_cost headkit_shared VERBATIM)

# The control tick of the firmware core for three axes, in instructions (tools/m4-cost.sh).
add_executable(headkit_m4_tick_cost tick_cost.cpp)
target_link_libraries(headkit_m4_tick_cost PRIVATE headkit_firmware headkit_plant)
target_compile_options(headkit_m4_tick_cost PRIVATE -ffreestanding)
headkit_strict(headkit_m4_tick_cost)
headkit_qemu_an386_executable(headkit_m4_tick_cost)
