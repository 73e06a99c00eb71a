// Reset and the vector table for mps2-an386: copy .data, clear .bss, enable the FPU
// (before any float code), run static constructors, main(), then exit QEMU.
#include <stdint.h>

#include "board.hpp"

extern "C" {
extern uint32_t __stack_top, __data_start, __data_end, __data_load, __bss_start, __bss_end;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int main();
void headkit_systick_handler();
void headkit_uart0_rx_handler();

[[noreturn]] void headkit_reset() {
  const uint32_t* src = &__data_load;
  for (uint32_t* dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
  for (uint32_t* dst = &__bss_start; dst < &__bss_end;) *dst++ = 0;
#if defined(__ARM_FP)
  volatile uint32_t& cpacr = *reinterpret_cast<volatile uint32_t*>(0xE000ED88u);
  cpacr = cpacr | (0xFu << 20);  // CP10, CP11 full access
  __asm__ volatile("dsb\n isb" ::: "memory");
#endif
  for (auto* f = __init_array_start; f < __init_array_end; ++f) (*f)();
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
    nullptr, nullptr, nullptr, nullptr,
    reinterpret_cast<const void*>(&headkit_fault),  // SVCall
    reinterpret_cast<const void*>(&headkit_fault),  // DebugMonitor
    nullptr,
    reinterpret_cast<const void*>(&headkit_fault),  // PendSV
    reinterpret_cast<const void*>(&headkit_systick_handler),
    reinterpret_cast<const void*>(&headkit_uart0_rx_handler),
    reinterpret_cast<const void*>(&headkit_fault),  // UART0 TX: never enabled
};
}
