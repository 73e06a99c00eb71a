// SPDX-License-Identifier: MIT
// The emulator's own model on hand-assembled code, so a check of the image can trust it:
// the NVIC's exception entry and return keep the interrupted context, a fault escalates to
// HardFault, an FPU instruction before CPACR faults and is reported, WFI sleeps until an
// event, an unmodelled register stops the run naming its address, a cleared interrupt
// flag stays asserted while its write is still crossing the AHB-APB bridge, an encoder
// timer captures its counter at the index's edges, and a home switch reads low while
// covered.
#include <gtest/gtest.h>
#include <unicorn/unicorn.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "stm32emu/machine.hpp"
#include "stm32emu/rules.hpp"

namespace headkit::stm32emu {
namespace {

constexpr uint32_t kStackTop = 0x20001000;
constexpr uint32_t kCodeOffset = 0x200;  // the code follows a 128-entry vector table
struct Labels {
  uint32_t reset, tim6, hardfault, usagefault;
};

// A flash image: the vector table (SP, reset, HardFault, the three configurable faults
// pointing at `usagefault`, TIM6), then the code's halfwords.
ElfImage tiny_image(const std::vector<uint16_t>& code, Labels l) {
  std::vector<uint8_t> bytes(kCodeOffset + 2 * code.size(), 0);
  auto word = [&](int index, uint32_t value) { std::memcpy(&bytes[4 * static_cast<size_t>(index)], &value, 4); };
  auto thumb = [](uint32_t offset) { return kFlashBase + kCodeOffset + offset + 1; };
  word(0, kStackTop);
  word(kExcReset, thumb(l.reset));
  word(kExcHardFault, thumb(l.hardfault));
  for (int e : {kExcMemManage, kExcBusFault, kExcUsageFault}) word(e, thumb(l.usagefault));
  word(kFirstIrqException + kIrqTim6Dac, thumb(l.tim6));
  std::memcpy(&bytes[kCodeOffset], code.data(), 2 * code.size());
  return ElfImage::from_bytes(kFlashBase, bytes);
}

// r0..r3 = 1..4; enable and pend IRQ 54 through NVIC_ISER1/ISPR1; nop; r5 = 7; b .
// The handler sets r0 = 99, stores it at 0x20000800 and returns.
const std::vector<uint16_t> kRoundTrip = {
    0x2001, 0x2102, 0x2203, 0x2304, 0x4c08, 0xf44f, 0x0780, 0x6027, 0x4c07, 0x6027, 0xbf00, 0x2507, 0xe7fe, 0x2063,
    0x4e05, 0x6030, 0x4770, 0x2503, 0xe7fe, 0x2506, 0xe7fe, 0x0000, 0xe104, 0xe000, 0xe204, 0xe000, 0x0800, 0x2000};
// nop; vmov s0, r0 (CPACR still 0); udf #0; the HardFault handler reads IPSR into r5.
const std::vector<uint16_t> kFaults = {0xbf00, 0xee00, 0x0a10, 0xde00, 0xe7fe, 0x4770,
                                       0xf3ef, 0x8505, 0xe7fe, 0x2506, 0xe7fe};
// ldr r0, =0x40013000 (SPI1, not modelled); ldr r1, [r0]
const std::vector<uint16_t> kUnmodelled = {0x4802, 0x6801, 0xe7fe, 0x4770, 0xe7fe, 0xe7fe, 0x3000, 0x4001};
// wfi; movs r5, #1; b .
const std::vector<uint16_t> kSleep = {0xbf30, 0x2501, 0xe7fe, 0x4770, 0xe7fe, 0xe7fe};

TEST(Stm32Emulator, AnInterruptIsTakenAndReturnsWithTheInterruptedRegistersIntact) {
  Machine m(tiny_image(kRoundTrip, {0, 26, 34, 38}));
  ASSERT_TRUE(m.run_instructions(40).ok());
  const int tim6 = kFirstIrqException + kIrqTim6Dac;
  EXPECT_EQ(m.soc().scs.entries(tim6), 1u);
  EXPECT_EQ(m.reg(UC_ARM_REG_R0), 1u) << "r0 is restored from the frame";
  EXPECT_EQ(m.reg(UC_ARM_REG_R3), 4u);
  EXPECT_EQ(m.reg(UC_ARM_REG_R5), 7u) << "thread mode resumed after the handler";
  EXPECT_EQ(m.reg(UC_ARM_REG_SP), kStackTop) << "the frame is popped";
  EXPECT_EQ(m.reg(UC_ARM_REG_IPSR), 0u);
  uint32_t mark = 0;
  std::memcpy(&mark, m.soc().memory(0x20000800, 4), 4);
  EXPECT_EQ(mark, 99u) << "the handler ran";
  EXPECT_EQ(m.lowest_sp(), kStackTop - 32) << "the eight-word frame";
}

TEST(Stm32Emulator, AnFpuInstructionBeforeCpacrFaultsAndEscalatesToHardFault) {
  Machine m(tiny_image(kFaults, {0, 10, 12, 18}));
  ASSERT_TRUE(m.run_instructions(20).ok());
  ASSERT_TRUE(m.first_fpu_instruction().has_value());
  EXPECT_FALSE(m.first_fpu_instruction()->cpacr_enabled);
  EXPECT_EQ(m.findings(Rule::fpu).size(), 1u);
  EXPECT_EQ(m.soc().scs.entries(kExcHardFault), 1u) << "UsageFault is disabled, so it escalates";
  EXPECT_EQ(m.reg(UC_ARM_REG_R5), static_cast<uint32_t>(kExcHardFault)) << "the handler saw IPSR 3";
  uint32_t cfsr = 0, hfsr = 0;
  m.soc().scs.read(scs::kCfsr, cfsr);
  m.soc().scs.read(scs::kHfsr, hfsr);
  EXPECT_NE(cfsr & (1u << scs::kNoCp), 0u);
  EXPECT_NE(hfsr & (1u << scs::kHfsrForced), 0u);
}

TEST(Stm32Emulator, AnUnmodelledRegisterStopsTheRunNamingItsAddress) {
  Machine m(tiny_image(kUnmodelled, {0, 6, 8, 10}));
  const RunResult r = m.run_instructions(10);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("0x40013000"), std::string::npos) << r.error;
}

TEST(Stm32Emulator, WfiSleepsUntilAnEventAndTimeJumpsToIt) {
  Machine m(tiny_image(kSleep, {0, 6, 8, 10}));
  EXPECT_EQ(m.run_until_asleep(1e-3).stop, RunResult::Stop::asleep);
  EXPECT_TRUE(m.asleep());
  ASSERT_TRUE(m.run_for(2e-3).ok());
  EXPECT_EQ(m.instructions(), 1u) << "asleep, nothing executes";
  EXPECT_NEAR(m.time_s(), 2e-3 + 1 / 16e6, 1e-12) << "the WFI's cycle at 16 MHz, then 2 ms asleep";
  m.raise_tim6_update();  // TIM6's interrupt is not enabled: nothing to wake for
  ASSERT_TRUE(m.run_for(1e-3).ok());
  EXPECT_EQ(m.reg(UC_ARM_REG_R5), 0u);
}

TEST(Stm32Emulator, AClearedFlagStaysAssertedWhileItsWriteCrossesTheApbBridge) {
  Machine m(tiny_image(kSleep, {0, 6, 8, 10}));
  Soc& soc = m.soc();
  ASSERT_EQ(soc.write(kRccBase + rcc::kApb1Enr, 4, 1u << rcc::kTim6En, false), BusResult::ok);
  ASSERT_EQ(soc.write(kTim6Base + tim::kDier, 4, 1u << tim::kUie, false), BusResult::ok);
  soc.tim6.raise_update();
  EXPECT_TRUE(soc.irq_lines().test(kIrqTim6Dac));
  ASSERT_EQ(soc.write(kTim6Base + tim::kSr, 4, 0, false), BusResult::ok);
  EXPECT_TRUE(soc.irq_lines().test(kIrqTim6Dac)) << "the write is still on its way";
  soc.complete_posted_writes();  // what a DSB, or reading the register back, does
  EXPECT_FALSE(soc.irq_lines().test(kIrqTim6Dac));
  soc.tim6.raise_update();
  ASSERT_EQ(soc.write(kTim6Base + tim::kSr, 4, 0, false), BusResult::ok);
  soc.time.add_cycles(soc.time.cpu_hz() / 1000);  // a millisecond later it has arrived
  EXPECT_FALSE(soc.irq_lines().test(kIrqTim6Dac));
}

// USART1 at 921,600 baud fed by DMA2 stream 7 (channel 4) from SRAM: every byte reaches
// the host once and in order (a transfer's write to DR raises the next request at once;
// serving it re-entrantly once sent one byte twice and skipped the next).
TEST(Stm32Emulator, AUsartTransmitFedByDmaSendsEveryByteOnceInOrder) {
  Machine m(tiny_image(kSleep, {0, 6, 8, 10}));
  Soc& soc = m.soc();
  auto put = [&](uint32_t address, uint32_t value) { ASSERT_EQ(soc.write(address, 4, value, false), BusResult::ok); };
  constexpr uint32_t kBuffer = 0x20000400, kBrr16MHz = 17;  // 16 MHz / 17 = 941 kbaud, within 2.2 %
  put(kRccBase + rcc::kAhb1Enr, (1u << rcc::kGpioAEn) | (1u << rcc::kDma2En));
  put(kRccBase + rcc::kApb2Enr, 1u << rcc::kUsart1En);
  constexpr uint32_t kAf7 = 7, kAlternate = 2, kPin9 = 9;
  put(kGpioABase + gpio::kAfrh, kAf7 << (4 * (kPin9 - 8)));
  put(kGpioABase + gpio::kModer, kAlternate << (2 * kPin9));
  std::vector<uint8_t> bytes;
  for (int i = 0; i < 40; ++i) bytes.push_back(static_cast<uint8_t>(3 * i + 1));
  std::memcpy(soc.memory(kBuffer, static_cast<uint32_t>(bytes.size())), bytes.data(), bytes.size());
  const uint32_t stream7 = kDma2Base + dma::kStream0 + 7 * dma::kStreamStride;
  put(stream7 + dma::kPar, kUsart1Base + usart::kDr);
  put(stream7 + dma::kM0ar, kBuffer);
  put(stream7 + dma::kNdtr, static_cast<uint32_t>(bytes.size()));
  put(kUsart1Base + usart::kBrr, kBrr16MHz);
  put(kUsart1Base + usart::kCr3, 1u << usart::kDmat);
  put(kUsart1Base + usart::kCr1, (1u << usart::kUe) | (1u << usart::kTe));
  put(stream7 + dma::kCr, dma::kChsel.of(4) | (1u << dma::kMinc) | dma::kDir.of(dma::kMemoryToPeripheral) | 1u);
  ASSERT_TRUE(m.run_for(1e-3).ok());
  EXPECT_EQ(m.wiring().host_take_received(), bytes);
  EXPECT_TRUE(rules::findings(m, {Rule::dma, Rule::unmodelled}).empty())
      << rules::join(rules::findings(m, {Rule::dma}));
}

// TIM2 counting the altitude encoder (PA0/PA1, x4) and capturing the index on CH3 (PA2),
// as RM0090 18.3.5 describes the input capture; the plant knocked into a coast through its
// index marks (once per motor turn), the registers read by the test (no CPU code).
TEST(Stm32Emulator, AnIndexEdgeLatchesTheCounterAsItWasAtTheEdgeAndAnUnreadOneOvercaptures) {
  Scenario s;
  s.start_deg = {{0.0, 0.0, 0.0}};
  Machine m(tiny_image(kSleep, {0, 6, 8, 10}), s);
  Soc& soc = m.soc();
  auto put = [&](uint32_t address, uint32_t value) { ASSERT_EQ(soc.write(address, 4, value, false), BusResult::ok); };
  auto get = [&](uint32_t offset) {
    uint32_t v = 0;
    EXPECT_EQ(soc.read(kTim2Base + offset, 4, v, false), BusResult::ok);
    return v;
  };
  constexpr uint32_t kAf1 = 1, kAlternate = 2, kModerResetA = 0xA8000000, kInputOnTi = 1, kEncoderX4 = 3;
  constexpr uint32_t kCc3If = 1u << 3, kCc3Of = 1u << 11, kCc3E = 1u << 8;
  put(kRccBase + rcc::kAhb1Enr, 1u << rcc::kGpioAEn);
  put(kRccBase + rcc::kApb1Enr, 1u << rcc::kTim2En);
  put(kGpioABase + gpio::kAfrl, kAf1 | kAf1 << 4 | kAf1 << 8);  // PA0, PA1, PA2: TIM2_CH1, CH2, CH3
  put(kGpioABase + gpio::kModer, kModerResetA | kAlternate | kAlternate << 2 | kAlternate << 4);
  put(kTim2Base + tim::kSmcr, kEncoderX4);
  put(kTim2Base + tim::kCcmr1, kInputOnTi | kInputOnTi << 8);
  put(kTim2Base + tim::kCcmr2, kInputOnTi);
  put(kTim2Base + tim::kCcer, kCc3E);
  put(kTim2Base + tim::kCnt, 0);
  put(kTim2Base + tim::kCr1, 1u << tim::kCen);
  plant::GearmotorPlant& p = m.wiring().plant(0);
  const int32_t counted_from = p.encoder_counts();
  const auto latched_counter = [&] { return static_cast<uint32_t>(p.index_latch().counts - counted_from); };
  // Turning at ~115 deg/s (knocked every millisecond against its friction): an index
  // every ~70 ms at 43:1.
  constexpr float kKnock_rad_s = 2.0f;
  const auto turn_for_ms = [&](int ms) {
    for (int i = 0; i < ms; ++i) {
      p.knock(kKnock_rad_s);
      ASSERT_TRUE(m.run_for(1e-3).ok());
      m.wiring().advance(soc.now_fs());
    }
  };
  turn_for_ms(200);
  const uint32_t sr = get(tim::kSr);  // the read takes the edges since the CCER write
  ASSERT_GE(p.index_latch().edges, 2u) << "the coast crossed fewer than two index marks";
  EXPECT_EQ(sr & (kCc3If | kCc3Of), kCc3If | kCc3Of) << "two unread edges: captured and overcaptured";
  EXPECT_EQ(get(tim::kCcr1 + 8), latched_counter()) << "CCR3 is the counter at the latest edge, not now";
  EXPECT_NE(get(tim::kCnt), latched_counter()) << "the axis coasted on past its index";
  EXPECT_EQ(get(tim::kSr) & (kCc3If | kCc3Of), kCc3Of) << "reading CCR3 clears CC3IF only";
  put(kTim2Base + tim::kSr, ~kCc3Of);
  // Read every millisecond: each edge once, no overcapture.
  uint32_t edges = p.index_latch().edges, captures = 0;
  for (int ms = 0; ms < 200; ++ms) {
    turn_for_ms(1);
    const uint32_t flags = get(tim::kSr);
    EXPECT_EQ(flags & kCc3Of, 0u) << "an overcapture with every edge read";
    if ((flags & kCc3If) == 0) continue;
    ++captures;
    EXPECT_EQ(get(tim::kCcr1 + 8), latched_counter());
  }
  EXPECT_EQ(captures, p.index_latch().edges - edges);
  EXPECT_GE(captures, 1u);
}

// The switches' lines (PC0-PC2, the board's pull-ups): low while the flag covers the
// switch (the joint at or above the edge, joint 0), high uncovered or with the wire cut.
TEST(Stm32Emulator, AHomeSwitchLineReadsLowExactlyWhileItsFlagCoversTheSwitch) {
  Scenario s;
  s.start_deg = {{5.0, -3.0, 5.0}};
  Machine m(tiny_image(kSleep, {0, 6, 8, 10}), s);
  Soc& soc = m.soc();
  ASSERT_EQ(soc.write(kRccBase + rcc::kAhb1Enr, 4, 1u << rcc::kGpioCEn, false), BusResult::ok);
  const auto lines = [&] {
    uint32_t v = 0;
    EXPECT_EQ(soc.read(kGpioABase + 2 * kBlockSize + gpio::kIdr, 4, v, false), BusResult::ok);
    return v & 7u;
  };
  EXPECT_EQ(lines(), 0b010u) << "alt and az_right covered, az_left not";
  m.wiring().plant(2).cut_switch();
  EXPECT_EQ(lines(), 0b110u) << "a cut wire reads uncovered";
  plant::GearmotorPlant& az_left = m.wiring().plant(1);
  double covered_at_deg = -1;
  for (int step = 0; step < 800 && covered_at_deg < -0.5; ++step) {
    az_left.knock(0.5f);  // ~29 deg/s toward the edge at joint 0
    ASSERT_TRUE(m.run_for(0.25e-3).ok());
    if ((lines() & 0b010u) == 0) covered_at_deg = az_left.load_angle_rad() * 180.0 / M_PI;
  }
  EXPECT_GE(covered_at_deg, 0.0) << "covered before the edge (or never)";
  EXPECT_LT(covered_at_deg, 0.05) << "read covered only well past the edge";
}

}  // namespace
}  // namespace headkit::stm32emu
