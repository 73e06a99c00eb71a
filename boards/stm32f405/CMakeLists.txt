# SPDX-License-Identifier: MIT
# The real head controller: STM32F405 (Cortex-M4F, 168 MHz). Builds in every Cortex-M4
# cross build; the build prints flash and RAM use and fails beyond the head's budget
# (64 KiB flash, 16 KiB RAM). Flash it with tools/flash-stm32.sh (openocd or st-flash).
add_executable(headkit_head_stm32f405 startup.cpp head_board.cpp main.cpp)
target_include_directories(headkit_head_stm32f405 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_link_libraries(headkit_head_stm32f405 PRIVATE headkit_firmware)
target_compile_options(headkit_head_stm32f405 PRIVATE -ffreestanding)
target_link_options(headkit_head_stm32f405 PRIVATE -nostartfiles -T${CMAKE_CURRENT_SOURCE_DIR}/linker.ld
                    -Wl,-Map=$<TARGET_FILE:headkit_head_stm32f405>.map)
set_target_properties(headkit_head_stm32f405 PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/linker.ld)
headkit_strict(headkit_head_stm32f405)
add_custom_command(TARGET headkit_head_stm32f405 POST_BUILD
  COMMAND arm-none-eabi-objcopy -O binary $<TARGET_FILE:headkit_head_stm32f405> $<TARGET_FILE_DIR:headkit_head_stm32f405>/headkit_head_stm32f405.bin
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/size_check.sh $<TARGET_FILE:headkit_head_stm32f405> 65536 16384
  VERBATIM)
add_custom_target(flash_stm32f405
  COMMAND bash ${PROJECT_SOURCE_DIR}/tools/flash-stm32.sh $<TARGET_FILE:headkit_head_stm32f405>
  DEPENDS headkit_head_stm32f405 USES_TERMINAL)
