// The mps2-an386 board as QEMU models it: CMSDK UART0, SysTick, and semihosting exit.
// Polled and minimal: enough for test and measurement images.
#pragma once

#include <stdint.h>

namespace headkit::board {

void uart_init();
void uart_write(char c);
void uart_write(const char* s);
void uart_write_dec(int64_t v);
void uart_write_hex(uint64_t v, int digits);

// SysTick on the processor clock (25 MHz), counting wraps in its interrupt. Under
// `-icount shift=0` one instruction is one virtual ns, so a tick is 40 instructions.
void ticks_start();
uint64_t ticks_now();
inline constexpr uint32_t kInstructionsPerTick = 40;

// Ends the QEMU run with this exit status (semihosting SYS_EXIT_EXTENDED).
[[noreturn]] void exit(int status);

}  // namespace headkit::board
