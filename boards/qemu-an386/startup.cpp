// SPDX-License-Identifier: MIT
// Reset and the vector table for mps2-an386: copy .data, clear .bss, enable the FPU
// (before any float code), run static constructors, main(), then exit QEMU.
#include <stdint.h>

#include "board.hpp"
#include "cortex_m_runtime.hpp"

extern "C" {
extern uint32_t __stack_top;
int main();
void headkit_systick_handler();
void headkit_uart0_rx_handler();

[[noreturn]] void headkit_reset() {
  headkit::board::start_c_runtime();
  headkit::board::uart_init();
  headkit::board::exit(main());
}

[[noreturn]] void headkit_fault() {
  headkit::board::uart_write("\r\nheadkit: fault\r\n");
  headkit::board::exit(99);
}

// Cortex-M vector table: initial SP, then handlers; SysTick is entry 15, then the
// external interrupts (IRQ 0: UART0 RX, IRQ 1: UART0 TX).
__attribute__((section(".vectors"), used)) const void* const headkit_vectors[18] = {
    &__stack_top,
    reinterpret_cast<const void*>(&headkit_reset),
    reinterpret_cast<const void*>(&headkit_fault),  // NMI
    reinterpret_cast<const void*>(&headkit_fault),  // HardFault
    reinterpret_cast<const void*>(&headkit_fault),  // MemManage
    reinterpret_cast<const void*>(&headkit_fault),  // BusFault
    reinterpret_cast<const void*>(&headkit_fault),  // UsageFault
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    reinterpret_cast<const void*>(&headkit_fault),  // SVCall
    reinterpret_cast<const void*>(&headkit_fault),  // DebugMonitor
    nullptr,
    reinterpret_cast<const void*>(&headkit_fault),  // PendSV
    reinterpret_cast<const void*>(&headkit_systick_handler),
    reinterpret_cast<const void*>(&headkit_uart0_rx_handler),
    reinterpret_cast<const void*>(&headkit_fault),  // UART0 TX: never enabled
};
}
