// SPDX-License-Identifier: MIT
// The loop rate is a next-boot key (protocol/config_keys.hpp): a record saved with it sets
// the rate the control core runs at when the image next boots, and the tick has to follow.
// Through the modelled USART and DMA the host sets loop_rate_hz and saves it; the image is
// reset with its flash kept (SYSRESETREQ's path: the CPU and the peripherals reset, the
// flash not); then what the head reports (identify, stats), what TIM6 was programmed with,
// the tick interrupts the emulated time holds, and the control time the head stamps on its
// frames must all say the saved rate. With no record, all of them say the default.
#include <gtest/gtest.h>

#include <string>

#include "headkit/protocol/config_keys.hpp"
#include "stm32_boot_fixture.hpp"

namespace headkit::stm32emu {
namespace {

using namespace test;

constexpr uint32_t kDefaultRate_hz = 10000;
constexpr uint32_t kSavedRate_hz = 8000;  // 125 us a tick
constexpr double kCountWindow_s = 0.1;
constexpr double kSaveTimeout_s = 2.0;  // an erase (250 ms a sector) and the record's words

// A system reset as SYSRESETREQ makes it (the flash keeps what was saved), then the boot to
// its first tick. Returns what failed, empty if it booted.
std::string reset_and_boot(Machine& m) {
  const uint64_t resets = m.resets();
  m.soc().request_reset(ResetCause::software);
  RunResult r = m.run_until([&] { return m.resets() > resets; }, 1e-3);
  if (!r.ok() || m.resets() == resets) return "no reset: " + r.error;
  const uint64_t ticks = m.soc().scs.entries(kTickException);
  r = m.run_until([&] { return m.soc().scs.entries(kTickException) > ticks; }, kBootTimeout_s);
  if (!r.ok()) return r.error;
  if (m.soc().scs.entries(kTickException) == ticks) return "no control tick within 0.2 s of the reset";
  return {};
}

// Everything that says the rate, from a head that has just booted.
void expect_runs_at(Machine& m, uint32_t rate_hz) {
  HostLink host(m);
  ASSERT_TRUE(host.handshake()) << "the identify request went unanswered";
  EXPECT_EQ(host.identify->loop_rate_hz, rate_hz) << "identify";

  // TIM6's update rate from what the image programmed and the APB1 timer clock.
  const Timer& tim6 = m.soc().tim6;
  const uint64_t apb1_timer_hz = m.soc().rcc.clocks().apb1_timer_hz;
  const uint64_t counts = (uint64_t{tim6.psc()} + 1) * (uint64_t{tim6.arr()} + 1);
  EXPECT_TRUE(tim6.running());
  EXPECT_EQ(apb1_timer_hz % counts, 0u) << "PSC " << tim6.psc() << ", ARR " << tim6.arr();
  EXPECT_EQ(apb1_timer_hz / counts, rate_hz)
      << "TIM6: PSC " << tim6.psc() << ", ARR " << tim6.arr() << " from " << apb1_timer_hz << " Hz";

  // The tick interrupts over a window of emulated time, and the control ticks the firmware
  // counted meanwhile; the control time it stamps on its replies moves by a period a tick.
  const auto before = host.request_stats();
  ASSERT_TRUE(before.has_value());
  const uint32_t before_us = host.stats_time_us;
  const uint64_t entries = m.soc().scs.entries(kTickException);
  const double start_s = m.time_s();
  ASSERT_TRUE(m.run_for(kCountWindow_s).ok());
  const double window_s = m.time_s() - start_s;  // the WFI's sleep included
  const auto ticked = static_cast<double>(m.soc().scs.entries(kTickException) - entries);
  const auto after = host.request_stats();
  ASSERT_TRUE(after.has_value());
  const uint32_t after_us = host.stats_time_us;
  EXPECT_EQ(before->loop_rate_hz, rate_hz) << "stats";
  const double expected_ticks = window_s * rate_hz;
  EXPECT_NEAR(ticked, expected_ticks, 1.0)
      << "TIM6 interrupts over " << window_s * static_cast<double>(m.soc().rcc.clocks().hclk_hz) << " HCLK cycles ("
      << window_s * 1e3 << " ms)";
  const uint32_t control_ticks = after->ticks - before->ticks;
  ASSERT_GT(control_ticks, 0u);
  const uint32_t advanced_us = (after_us - before_us) & protocol::kTimeMask;
  EXPECT_EQ(advanced_us, control_ticks * (1000000u / rate_hz))
      << "the control time moved " << advanced_us << " us over " << control_ticks << " control ticks ("
      << static_cast<double>(advanced_us) / control_ticks << " us a tick)";
}

TEST(Stm32LoopRate, ASavedLoopRateOf8000HzIsWhatTheTickTheTimerAndTheControlTimeRunAtAfterAReset) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  Machine m(*image);
  ASSERT_TRUE(boot_to_first_tick(m).has_value());
  {
    HostLink host(m);
    ASSERT_TRUE(host.handshake());
    protocol::ConfigSet set;
    set.key = static_cast<uint16_t>(protocol::HeadKey::loop_rate_hz);
    set.value = kSavedRate_hz;  // an integer key: the value's own bits
    ASSERT_TRUE(host.call(set)) << "config_set loop_rate_hz 8000";
    EXPECT_EQ(host.identify->loop_rate_hz, kDefaultRate_hz) << "a next-boot key: the running rate stays";
    ASSERT_TRUE(host.call(protocol::ConfigSave{}, kSaveTimeout_s)) << "config_save (every axis disabled)";
  }
  const std::string why = reset_and_boot(m);
  ASSERT_TRUE(why.empty()) << why;
  expect_runs_at(m, kSavedRate_hz);
}

TEST(Stm32LoopRate, WithNoSavedRecordTheTickTheTimerAndTheControlTimeRunAtTheDefault10kHz) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  Machine m(*image);
  ASSERT_TRUE(boot_to_first_tick(m).has_value());
  expect_runs_at(m, kDefaultRate_hz);
  // And after a reset with nothing saved, the same.
  const std::string why = reset_and_boot(m);
  ASSERT_TRUE(why.empty()) << why;
  expect_runs_at(m, kDefaultRate_hz);
}

}  // namespace
}  // namespace headkit::stm32emu
