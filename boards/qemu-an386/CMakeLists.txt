# SPDX-License-Identifier: MIT
# mps2-an386 (Cortex-M4F) as QEMU models it: startup, vector table, linker script, UART0
# (polled, or receiving by interrupt), SysTick timing, semihosting (exit, host files). Test and
# measurement images link this; headkit_head_qemu is the head controller itself.
add_library(headkit_board_qemu_an386 STATIC startup.cpp board.cpp semihosting.cpp)
target_include_directories(headkit_board_qemu_an386 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_compile_options(headkit_board_qemu_an386 PRIVATE -ffreestanding)
headkit_strict(headkit_board_qemu_an386)
set(HEADKIT_QEMU_AN386_LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/linker.ld CACHE INTERNAL "")

# An executable for the board: its own startup (no crt0), the linker script, nano newlib.
function(headkit_qemu_an386_executable target)
  target_link_libraries(${target} PRIVATE -Wl,--whole-archive headkit_board_qemu_an386 -Wl,--no-whole-archive)
  target_link_options(${target} PRIVATE -nostartfiles -T${HEADKIT_QEMU_AN386_LINKER_SCRIPT}
                      -Wl,-Map=$<TARGET_FILE:${target}>.map)
  set_target_properties(${target} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${HEADKIT_QEMU_AN386_LINKER_SCRIPT})
endfunction()

# The head controller with the plant models inside, its configuration flash in a host file
# (semihosting) when asked for: run it with tools/qemu-head.sh.
add_executable(headkit_head_qemu head_main.cpp semihosted_flash.cpp)
target_link_libraries(headkit_head_qemu PRIVATE headkit_firmware headkit_plant)
target_compile_options(headkit_head_qemu PRIVATE -ffreestanding)
headkit_strict(headkit_head_qemu)
headkit_qemu_an386_executable(headkit_head_qemu)
