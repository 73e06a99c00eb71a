// SPDX-License-Identifier: MIT
// The STM32F405 peripherals this board uses, as register blocks at their addresses
// (RM0090, Reference manual STM32F405/415 ...). Only what the head needs.
#pragma once

#include <stdint.h>

namespace headkit::stm32 {

struct Rcc {
  volatile uint32_t cr, pllcfgr, cfgr, cir, ahb1rstr, ahb2rstr, ahb3rstr, reserved0, apb1rstr, apb2rstr, reserved1[2],
      ahb1enr, ahb2enr, ahb3enr, reserved2, apb1enr, apb2enr;
};
struct Flash {
  volatile uint32_t acr;
};
struct Gpio {
  volatile uint32_t moder, otyper, ospeedr, pupdr, idr, odr, bsrr, lckr, afr[2];
};
struct Timer {  // TIM1..TIM8 share this layout (basic timers use a subset)
  volatile uint32_t cr1, cr2, smcr, dier, sr, egr, ccmr1, ccmr2, ccer, cnt, psc, arr, rcr, ccr[4], bdtr, dcr, dmar;
};
struct Usart {
  volatile uint32_t sr, dr, brr, cr1, cr2, cr3, gtpr;
};
struct DmaStream {
  volatile uint32_t cr, ndtr, par, m0ar, m1ar, fcr;
};
struct Dma {
  volatile uint32_t lisr, hisr, lifcr, hifcr;
  DmaStream stream[8];
};
struct Iwdg {
  volatile uint32_t kr, pr, rlr, sr;
};
struct Dwt {
  volatile uint32_t ctrl, cyccnt;
};

inline Rcc& rcc() { return *reinterpret_cast<Rcc*>(0x40023800u); }
inline Flash& flash() { return *reinterpret_cast<Flash*>(0x40023C00u); }
inline Gpio& gpio(char port) {
  return *reinterpret_cast<Gpio*>(0x40020000u + 0x400u * static_cast<uint32_t>(port - 'A'));
}
inline Timer& tim1() { return *reinterpret_cast<Timer*>(0x40010000u); }
inline Timer& tim2() { return *reinterpret_cast<Timer*>(0x40000000u); }
inline Timer& tim3() { return *reinterpret_cast<Timer*>(0x40000400u); }
inline Timer& tim4() { return *reinterpret_cast<Timer*>(0x40000800u); }
inline Timer& tim6() { return *reinterpret_cast<Timer*>(0x40001000u); }
inline Usart& usart2() { return *reinterpret_cast<Usart*>(0x40004400u); }
inline Dma& dma1() { return *reinterpret_cast<Dma*>(0x40026000u); }
inline Iwdg& iwdg() { return *reinterpret_cast<Iwdg*>(0x40003000u); }
inline Dwt& dwt() { return *reinterpret_cast<Dwt*>(0xE0001000u); }
inline volatile uint32_t& demcr() { return *reinterpret_cast<volatile uint32_t*>(0xE000EDFCu); }
inline volatile uint32_t& nvic_iser(int n) { return reinterpret_cast<volatile uint32_t*>(0xE000E100u)[n]; }

inline constexpr uint32_t kSysclkHz = 168000000, kApb1Hz = 42000000, kApb1TimerHz = 84000000, kApb2TimerHz = 168000000;
inline constexpr int kTim6Irq = 54;

}  // namespace headkit::stm32
