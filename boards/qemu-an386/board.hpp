// SPDX-License-Identifier: MIT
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

// The board's 25 MHz clock (the FPGA block's COUNTER, extended to 64 bits; SysTick runs
// too, for wake-ups). Under `-icount shift=0` one instruction is one virtual ns, so a tick
// is 40 instructions.
void ticks_start();
uint64_t ticks_now();
inline constexpr uint32_t kInstructionsPerTick = 40;
inline constexpr uint32_t kSysTickHz = 25000000;

// SysTick as a periodic interrupt at `hz` instead: periods() counts them (and may miss
// some when the emulator is late; ticks_now() never does).
void periodic_start(uint32_t hz);
uint32_t periods();

// UART0 receive by interrupt into a 1 KiB ring (the UART itself holds one byte); false
// when nothing is waiting.
void uart_rx_interrupt_enable();
bool uart_read(uint8_t& byte);
uint32_t uart_rx_overruns();
// Writes without waiting forever: false if the UART stayed full (no one is reading).
bool uart_try_write(uint8_t byte);
// One byte if the UART can take it now (never waits): false when it is full.
bool uart_write_now(uint8_t byte);

// Sleeps until the next interrupt.
inline void wait_for_interrupt() { __asm__ volatile("wfi"); }

// Ends the QEMU run with this exit status (semihosting SYS_EXIT_EXTENDED).
[[noreturn]] void exit(int status);

}  // namespace headkit::board
