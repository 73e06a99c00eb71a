// SPDX-License-Identifier: MIT
// Reset, clocks and the vector table of the STM32F405: 8 MHz crystal -> PLL -> 168 MHz
// SYSCLK (AHB 168, APB1 42, APB2 84 MHz; 48 MHz for USB), flash at 5 wait states with the
// prefetch and caches on (RM0090 3.5.1: 5 WS at 168 MHz and 2.7-3.6 V).
#include <stdint.h>

#include "cortex_m_runtime.hpp"
#include "registers.hpp"

extern "C" {
extern uint32_t __stack_top;
int main();
void headkit_tim6_handler();

namespace {
void clocks_168mhz() {
  using namespace headkit::stm32;
  rcc().cr |= 1u << 16;               // HSE on
  while (!(rcc().cr & (1u << 17))) {  // HSE ready
  }
  flash().acr = 5u | (1u << 8) | (1u << 9) | (1u << 10);  // 5 WS, prefetch, I-cache, D-cache
  // PLL: /M 8 -> 1 MHz, *N 336 -> 336 MHz, /P 2 -> 168 MHz, /Q 7 -> 48 MHz; source HSE.
  rcc().pllcfgr = 8u | (336u << 6) | (0u << 16) | (1u << 22) | (7u << 24);
  rcc().cfgr = (0u << 4) | (5u << 10) | (4u << 13);  // AHB /1, APB1 /4, APB2 /2
  rcc().cr |= 1u << 24;                              // PLL on
  while (!(rcc().cr & (1u << 25))) {
  }
  rcc().cfgr = (rcc().cfgr & ~3u) | 2u;  // SYSCLK = PLL
  while ((rcc().cfgr & (3u << 2)) != (2u << 2)) {
  }
}
}  // namespace

[[noreturn]] void headkit_reset() {
  headkit::board::start_c_runtime();
  clocks_168mhz();
  main();
  for (;;) {
  }
}

// Anything unexpected: the motors must stop, so spin until the independent watchdog
// resets the board (its reset leaves the timers, and so the bridges, off).
[[noreturn]] void headkit_fault() {
  for (;;) {
  }
}

}  // extern "C"

// 16 core entries, then the 82 interrupts of the STM32F405; TIM6_DAC is IRQ 54. Every
// other entry is the fault handler (the reserved ones are never taken).
using Handler = void (*)();
constexpr int kHandlerCount = 15 + 82;
constexpr Handler handler_at(int i) {
  return i == 0 ? &headkit_reset : i == 15 + headkit::stm32::kTim6Irq ? &headkit_tim6_handler : &headkit_fault;
}
struct VectorTable {
  const void* stack_top;
  Handler handlers[kHandlerCount];
};
template <int... I>
struct Indices {};
template <int N, int... I>
struct MakeIndices : MakeIndices<N - 1, N - 1, I...> {};
template <int... I>
struct MakeIndices<0, I...> {
  using type = Indices<I...>;
};
template <int... I>
constexpr VectorTable vectors(Indices<I...>) {
  return {&__stack_top, {handler_at(I)...}};
}
__attribute__((section(".vectors"), used))
const VectorTable headkit_vectors = vectors(MakeIndices<kHandlerCount>::type{});
