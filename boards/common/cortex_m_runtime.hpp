// SPDX-License-Identifier: MIT
// What every Cortex-M image does before main(): copy .data from flash, clear .bss, give
// the FPU's coprocessors full access (before any float code), run static constructors.
// The linker scripts of boards/* define the symbols.
#pragma once

#include <stdint.h>

extern "C" {
extern uint32_t __data_start, __data_end, __data_load, __bss_start, __bss_end;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
}

namespace headkit::board {

inline void start_c_runtime() {
  const uint32_t* src = &__data_load;
  for (uint32_t* dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
  for (uint32_t* dst = &__bss_start; dst < &__bss_end;) *dst++ = 0;
#if defined(__ARM_FP)
  volatile uint32_t& cpacr = *reinterpret_cast<volatile uint32_t*>(0xE000ED88u);
  cpacr = cpacr | (0xFu << 20);  // CP10, CP11
  __asm__ volatile("dsb\n isb" ::: "memory");
#endif
  for (auto* f = __init_array_start; f < __init_array_end; ++f) (*f)();
}

}  // namespace headkit::board
