// SPDX-License-Identifier: MIT
// HeadBoard::init on the fake register file: every pin's alternate function from the
// datasheet's table and written before its mode, the pins' speeds and pulls, the host
// link's BRR and DMA streams (RM0090 table 43), TIM8's break and idle configuration before
// its pins are handed over, the debugger freezes, the watchdog's sequence, the tick, and the
// reset cause read before it is cleared.
#include <gtest/gtest.h>

#include "board_registers_fixture.hpp"
#include "head_board.hpp"
#include "pins.hpp"
#include "registers/cortex_m4.hpp"
#include "registers/dbgmcu.hpp"
#include "registers/dma.hpp"
#include "registers/flash.hpp"
#include "registers/iwdg.hpp"
#include "registers/rcc.hpp"
#include "registers/tim.hpp"
#include "registers/usart.hpp"

namespace headkit::stm32::test {
namespace {

constexpr uint32_t kLoopRate_hz = 10000;

uint32_t gpio_reg(Port port, size_t offset) { return gpio_base(port) + static_cast<uint32_t>(offset); }
uint32_t tim_reg(uint32_t base, size_t offset) { return base + static_cast<uint32_t>(offset); }
uint32_t two_bits(uint32_t reg, unsigned pin) { return (reg >> (2 * pin)) & 3u; }
// GPIOx_AFRL / AFRH of a pin.
uint32_t afr_reg(Port port, unsigned pin) {
  return gpio_reg(port, offsetof(Gpio, afr) + sizeof(uint32_t) * size_t{pin / 8});
}
uint32_t af_of(Port port, unsigned pin) {
  const uint32_t afr = fake::FakeRegisterFile::instance().stored(afr_reg(port, pin));
  return (afr >> (4 * (pin % 8))) & 0xFu;
}

// STM32F405xx datasheet, table 9 (alternate function mapping), the rows of the pins the
// board uses: written here from the datasheet, not from pins.hpp.
struct DatasheetAf {
  Port port;
  unsigned pin, af;
  const char* function;
};
constexpr DatasheetAf kDatasheet[] = {
    {Port::c, 6, 3, "TIM8_CH1"},  {Port::c, 7, 3, "TIM8_CH2"},  {Port::c, 8, 3, "TIM8_CH3"},
    {Port::a, 6, 3, "TIM8_BKIN"}, {Port::a, 0, 1, "TIM2_CH1"},  {Port::a, 1, 1, "TIM2_CH2"},
    {Port::b, 4, 2, "TIM3_CH1"},  {Port::b, 5, 2, "TIM3_CH2"},  {Port::b, 6, 2, "TIM4_CH1"},
    {Port::b, 7, 2, "TIM4_CH2"},  {Port::a, 9, 7, "USART1_TX"}, {Port::a, 10, 7, "USART1_RX"},
    {Port::a, 2, 1, "TIM2_CH3"},  {Port::c, 9, 2, "TIM3_CH4"},  {Port::b, 8, 2, "TIM4_CH3"},
};

// GPIOx_MODER at reset (RM0090 8.4.1): the debug port's pins in AF mode.
constexpr uint32_t kResetModer[3] = {0xA8000000u, 0x00000280u, 0};

class Stm32BoardInit : public Stm32BoardRegisters {
 protected:
  void init() {
    board.init();
    board.start_ticks(kLoopRate_hz);
  }
  HeadBoard board;
};

TEST_F(Stm32BoardInit, EveryAlternateFunctionIsTheDatasheetsForThePinoutsFunction) {
  init();
  for (const DatasheetAf& row : kDatasheet) {
    EXPECT_EQ(two_bits(file().stored(gpio_reg(row.port, offsetof(Gpio, moder))), row.pin), 2u) << row.function;
    EXPECT_EQ(af_of(row.port, row.pin), row.af) << row.function;
  }
  // No other pin is in AF mode but SWD's PA13/PA14 (and PA15/PB3, JTAG, left as reset had them).
  size_t af_pins = 0;
  for (Port port : {Port::a, Port::b, Port::c}) {
    for (unsigned pin = 0; pin < 16; ++pin) af_pins += two_bits(file().stored(gpio_reg(port, 0)), pin) == 2;
  }
  EXPECT_EQ(af_pins, std::size(kDatasheet) + 4);
}

TEST_F(Stm32BoardInit, EachPinsAlternateFunctionIsWrittenBeforeItsMode) {
  init();
  for (const DatasheetAf& row : kDatasheet) {
    const uint32_t afr = afr_reg(row.port, row.pin);
    const uint32_t moder = gpio_reg(row.port, offsetof(Gpio, moder));
    const long af_written = first_write(afr, [&](uint32_t v) { return ((v >> (4 * (row.pin % 8))) & 0xFu) == row.af; });
    // The write that turns the pin to AF mode (PB4 is in AF mode from reset, on AF0:
    // NJTRST, and goes straight from AF0 to AF2 at its AFR write).
    uint32_t mode = kResetModer[static_cast<int>(row.port)];
    long mode_af = -1;
    const auto& log = file().log();
    for (size_t i = 0; i < log.size() && mode_af < 0; ++i) {
      if (!log[i].write || log[i].address != moder) continue;
      if (two_bits(mode, row.pin) != 2 && two_bits(log[i].value, row.pin) == 2) mode_af = static_cast<long>(i);
      mode = log[i].value;
    }
    ASSERT_GE(af_written, 0) << row.function;
    if (two_bits(kResetModer[static_cast<int>(row.port)], row.pin) == 2) continue;
    ASSERT_GE(mode_af, 0) << row.function;
    EXPECT_LT(af_written, mode_af) << row.function;
  }
}

TEST_F(Stm32BoardInit, BridgePinsAreSlowAndTheInputsArePulledAsTheWiringNeeds) {
  init();
  for (int axis = 0; axis < 3; ++axis) {
    for (Pin p : {pins::kPwm[axis], pins::kDirection[axis], pins::kEnable[axis]}) {
      EXPECT_LE(two_bits(file().stored(gpio_reg(p.port, offsetof(Gpio, ospeedr))), p.number), 1u);  // low, medium
    }
    for (Pin p : {pins::kDirection[axis], pins::kEnable[axis]}) {
      EXPECT_EQ(two_bits(file().stored(gpio_reg(p.port, offsetof(Gpio, moder))), p.number), 1u);    // output
      EXPECT_EQ(two_bits(file().stored(gpio_reg(p.port, offsetof(Gpio, ospeedr))), p.number), 0u);  // low
      EXPECT_FALSE(model->output(p.port, p.number));
    }
  }
  EXPECT_EQ(two_bits(file().stored(gpio_reg(Port::a, offsetof(Gpio, pupdr))), 6), 1u);   // e-stop pulled up
  EXPECT_EQ(two_bits(file().stored(gpio_reg(Port::a, offsetof(Gpio, pupdr))), 10), 1u);  // RX pulled up
  EXPECT_EQ(two_bits(file().stored(gpio_reg(Port::c, offsetof(Gpio, moder))), 11), 1u);  // the tick test pin
  // The index inputs (AF) and the home switches (inputs, PC0..PC2) pulled up: unplugged, a
  // steady high (no index edge; a switch "not covered").
  for (Pin p : {Pin{Port::a, 2}, Pin{Port::c, 9}, Pin{Port::b, 8}, Pin{Port::c, 0}, Pin{Port::c, 1}, Pin{Port::c, 2}})
    EXPECT_EQ(two_bits(file().stored(gpio_reg(p.port, offsetof(Gpio, pupdr))), p.number), 1u) << int(p.number);
  for (unsigned pin : {0u, 1u, 2u})
    EXPECT_EQ(two_bits(file().stored(gpio_reg(Port::c, offsetof(Gpio, moder))), pin), 0u);
}

TEST_F(Stm32BoardInit, TheHostLinkRunsAt921600BaudOnDma2Streams2And7Channel4) {
  init();
  EXPECT_EQ(file().stored(kUsart1Base + offsetof(Usart, brr)), 0x5Bu);
  const uint32_t cr1 = file().stored(kUsart1Base + offsetof(Usart, cr1));
  EXPECT_EQ(cr1, usart::cr1::ue | usart::cr1::te | usart::cr1::re);  // 8N1, 16x oversampling
  EXPECT_EQ(file().stored(kUsart1Base + offsetof(Usart, cr3)), usart::cr3::dmar | usart::cr3::dmat);
  const uint32_t s2 = kDma2Base + offsetof(Dma, stream) + 2 * sizeof(DmaStream);
  const uint32_t s7 = kDma2Base + offsetof(Dma, stream) + 7 * sizeof(DmaStream);
  const uint32_t rx = file().stored(s2 + offsetof(DmaStream, cr)), tx = file().stored(s7 + offsetof(DmaStream, cr));
  EXPECT_EQ(dma::sxcr::chsel::decode(rx), 4u);
  EXPECT_EQ(dma::sxcr::chsel::decode(tx), 4u);
  EXPECT_EQ(dma::sxcr::dir::decode(rx), dma::sxcr::dir_peripheral_to_memory);
  EXPECT_EQ(dma::sxcr::dir::decode(tx), dma::sxcr::dir_memory_to_peripheral);
  EXPECT_NE(rx & dma::sxcr::circ, 0u);
  EXPECT_NE(rx & dma::sxcr::en, 0u);
  EXPECT_EQ(tx & dma::sxcr::en, 0u);                                     // nothing to send yet
  EXPECT_EQ(file().stored(s2 + offsetof(DmaStream, par)), 0x40011004u);  // USART1 DR
  EXPECT_EQ(file().stored(s7 + offsetof(DmaStream, par)), 0x40011004u);
  EXPECT_EQ(file().stored(s2 + offsetof(DmaStream, ndtr)), HostLink::kRxSize);
  const uint32_t enables = file().stored(kRccBase + offsetof(Rcc, ahb1enr));
  EXPECT_NE(enables & rcc::ahb1enr::dma2en, 0u);
  EXPECT_NE(file().stored(kRccBase + offsetof(Rcc, apb2enr)) & rcc::apb2enr::usart1en, 0u);
}

TEST_F(Stm32BoardInit, Tim8DrivesItsOutputsInactiveAndTakesTheBreakBeforeItGetsItsPins) {
  init();
  const uint32_t bdtr = file().stored(tim_reg(kTim8Base, offsetof(Timer, bdtr)));
  EXPECT_EQ(bdtr & tim::bdtr::moe, 0u);
  EXPECT_EQ(bdtr & tim::bdtr::aoe, 0u);
  EXPECT_EQ(bdtr & (tim::bdtr::bke | tim::bdtr::bkp | tim::bdtr::ossi),
            tim::bdtr::bke | tim::bdtr::bkp | tim::bdtr::ossi);
  EXPECT_EQ(tim::bdtr::lock::decode(bdtr), tim::bdtr::lock_level_1);
  EXPECT_EQ(file().stored(tim_reg(kTim8Base, offsetof(Timer, cr2))), 0u);  // idle low
  EXPECT_EQ(file().stored(tim_reg(kTim8Base, offsetof(Timer, arr))), 8399u);
  EXPECT_EQ(file().stored(tim_reg(kTim8Base, offsetof(Timer, psc))), 0u);
  const long break_set = first_write(tim_reg(kTim8Base, offsetof(Timer, bdtr)));
  const long outputs_on = first_write(tim_reg(kTim8Base, offsetof(Timer, ccer)));
  for (int axis = 0; axis < 3; ++axis) {
    const Pin p = pins::kPwm[axis];
    const long handed = first_write(gpio_reg(p.port, offsetof(Gpio, moder)),
                                    [&](uint32_t v) { return two_bits(v, p.number) == 2; });
    EXPECT_LT(break_set, handed);
    EXPECT_LT(outputs_on, handed);
  }
}

TEST_F(Stm32BoardInit, ADebuggerHaltFreezesTim8TheTickAndTheWatchdog) {
  init();
  EXPECT_NE(file().stored(kDbgmcuBase + offsetof(Dbgmcu, apb2_fz)) & dbgmcu::apb2_fz::dbg_tim8_stop, 0u);
  const uint32_t apb1 = file().stored(kDbgmcuBase + offsetof(Dbgmcu, apb1_fz));
  EXPECT_NE(apb1 & dbgmcu::apb1_fz::dbg_iwdg_stop, 0u);
  EXPECT_NE(apb1 & dbgmcu::apb1_fz::dbg_tim6_stop, 0u);
}

TEST_F(Stm32BoardInit, TheWatchdogStartsThenTakesItsPrescalerAndReload) {
  init();
  const uint32_t kr = kIwdgBase + offsetof(Iwdg, kr);
  EXPECT_EQ(file().writes_to(kr), (std::vector<uint32_t>{0xCCCCu, 0x5555u, 0xAAAAu}));
  EXPECT_EQ(file().stored(kIwdgBase + offsetof(Iwdg, pr)), 3u);
  EXPECT_EQ(file().stored(kIwdgBase + offsetof(Iwdg, rlr)), 49u);
  EXPECT_LT(first_write(kIwdgBase + offsetof(Iwdg, rlr)), first_write(kr, [](uint32_t v) { return v == 0xAAAAu; }));
}

TEST_F(Stm32BoardInit, TheTickIsTim6At10kHzOnIrq54) {
  init();
  EXPECT_EQ(file().stored(tim_reg(kTim6Base, offsetof(Timer, psc))), 0u);
  EXPECT_EQ(file().stored(tim_reg(kTim6Base, offsetof(Timer, arr))), 8399u);  // 84 MHz / 10 kHz
  EXPECT_EQ(file().stored(tim_reg(kTim6Base, offsetof(Timer, dier))), tim::dier::uie);
  EXPECT_NE(file().stored(kNvicBase + offsetof(Nvic, iser) + 4) & bit(54 - 32), 0u);
  for (uint32_t base : {kTim2Base, kTim3Base, kTim4Base}) {
    EXPECT_EQ(tim::smcr::sms::decode(file().stored(tim_reg(base, offsetof(Timer, smcr)))), 3u);
  }
  EXPECT_EQ(file().stored(tim_reg(kTim2Base, offsetof(Timer, arr))), 0xFFFFFFFFu);
}

TEST_F(Stm32BoardInit, TheResetCauseIsReadBeforeItsFlagsAreCleared) {
  fake::Scenario s;
  s.rcc_csr_flags = rcc::csr::iwdgrstf | rcc::csr::pinrstf;
  s.bor_lev = 0;
  use(s);
  init();
  EXPECT_EQ(board.reset_cause(), ResetCause::independent_watchdog);
  EXPECT_EQ(board.bor_level(), BorLevel::level_3);
  const uint32_t csr = kRccBase + offsetof(Rcc, csr);
  EXPECT_EQ(file().stored(csr) & 0xFE000000u, 0u);
  const auto& log = file().log();
  long read = -1;
  for (size_t i = 0; i < log.size() && read < 0; ++i) {
    if (!log[i].write && log[i].address == csr) read = static_cast<long>(i);
  }
  EXPECT_GE(read, 0);
  EXPECT_LT(read, first_write(csr, [](uint32_t v) { return (v & rcc::csr::rmvf) != 0; }));
}

TEST_F(Stm32BoardInit, ABrownOutLevelLeftOffIsReported) {
  fake::Scenario s;
  s.bor_lev = 3;
  use(s);
  init();
  EXPECT_EQ(board.bor_level(), BorLevel::off);
}

}  // namespace
}  // namespace headkit::stm32::test
