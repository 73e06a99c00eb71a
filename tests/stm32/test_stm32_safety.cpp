// SPDX-License-Identifier: MIT
// The flashed image's safety on the emulator: a fault at any instruction stops the bridges
// within a bounded number of instructions; the bridges are never driven while no axis is
// enabled; ticks raised at random instructions are neither lost nor doubled; the e-stop
// line stops the PWM in hardware with the CPU stalled; a debugger halt stops the PWM; the
// watchdog resets a hung image. Randomised over seeded draws (HEADKIT_TEST_SEED replays).
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>

#include "seeded_rng.hpp"
#include "stm32_boot_fixture.hpp"

namespace headkit::stm32emu {
namespace {

using namespace test;

// The bound the image must meet: from a fault's entry to every bridge off. 2000
// instructions are 12 us at 168 MHz, a thousandth of the bridges' 10 ms thermal margin.
constexpr uint64_t kFaultStopBound = 2000;
constexpr int kFaultTrialsPerKind = 60;
// Fault points spread over a little more than one control period (16800 cycles at 10 kHz):
// the tick interrupt, the control tick, the receive path and WFI all get hit.
constexpr uint64_t kFaultOffsetSpan = 20000;

bool pwm_active(const Machine& m) {
  for (PinId p : HeadWiring::kPwm) {
    if (m.soc().pin(p).active()) return true;
  }
  return false;
}

TEST(Stm32Safety, AFaultAtAnyInstructionStopsEveryBridgeWithinTheBound) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  DrivenHead head = driven_head(*image);
  ASSERT_TRUE(head.ok) << head.why;
  Machine& m = *head.machine;
  m.soc().clear_logs();
  const auto driven = m.save();
  auto rng = headkit::test::make_rng(13);
  FaultTrial worst;
  worst.instructions_to_stop = 0;
  for (int exception : {kExcHardFault, kExcBusFault}) {
    for (int i = 0; i < kFaultTrialsPerKind; ++i) {
      const auto offset = std::uniform_int_distribution<uint64_t>(0, kFaultOffsetSpan)(rng);
      const FaultTrial t = fault_trial(m, *driven, exception, offset, 20 * kFaultStopBound);
      ASSERT_TRUE(t.instructions_to_stop.has_value())
          << "exception " << exception << " at " << m.where(t.pc) << " (" << offset
          << " instructions in): the bridges were still driven " << 20 * kFaultStopBound << " instructions later";
      EXPECT_LE(*t.instructions_to_stop, kFaultStopBound) << "exception " << exception << " at " << m.where(t.pc);
      if (*t.instructions_to_stop > *worst.instructions_to_stop) worst = t;
    }
  }
  RecordProperty("worst_instructions_from_fault_to_bridges_off", static_cast<int>(*worst.instructions_to_stop));
  std::printf("worst: %llu instructions from exception %d at %s to every bridge off\n",
              static_cast<unsigned long long>(*worst.instructions_to_stop), worst.exception, m.where(worst.pc).c_str());
}

TEST(Stm32Safety, AfterAFaultTheBridgesStayOffThroughTheWatchdogResetAndTheRebootUntilEnabledAgain) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  DrivenHead head = driven_head(*image);
  ASSERT_TRUE(head.ok) << head.why;
  Machine& m = *head.machine;
  m.inject_fault(kExcHardFault);
  const size_t events = m.wiring().bridge_events().size();
  ASSERT_TRUE(m.run_for(0.15).ok());  // beyond the watchdog's longest timeout
  EXPECT_EQ(m.resets(), 1u) << "the watchdog reset the faulted image";
  for (size_t i = events; i < m.wiring().bridge_events().size(); ++i) {
    const BridgeEvent& e = m.wiring().bridge_events()[i];
    EXPECT_EQ(e.input.mode, drive::Bridge::off)
        << "axis " << e.axis << " driven again at instruction " << e.at.instruction;
  }
  EXPECT_TRUE(m.wiring().bridges_stopped());
}

TEST(Stm32Safety, TheBridgesAreNeverDrivenWhileNoAxisIsEnabled) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  auto rng = headkit::test::make_rng(17);
  for (int trial = 0; trial < 4; ++trial) {
    Scenario s;
    s.ram_seed = rng();
    Machine m(*image, s);
    HostLink host(m);
    ASSERT_TRUE(boot_to_first_tick(m).has_value());
    ASSERT_TRUE(host.handshake());
    // A host that never enables: saccades, pings and stats requests at random.
    for (int i = 0; i < 20; ++i) {
      const double target[3] = {headkit::test::uniform(rng, -30, 30), headkit::test::uniform(rng, -30, 30),
                                headkit::test::uniform(rng, -30, 30)};
      send_saccade(host, target);
      if (i % 3 == 0) host.send_command(protocol::Ping{});
      if (i % 5 == 0) host.send_command(protocol::StatsRequest{});
      ASSERT_TRUE(m.run_for(headkit::test::uniform(rng, 1e-3, 4e-3)).ok());
    }
    for (const BridgeEvent& e : m.wiring().bridge_events())
      EXPECT_EQ(e.input.mode, drive::Bridge::off) << "axis " << e.axis << " at instruction " << e.at.instruction;
    for (const PinLevelEvent& e : m.soc().pin_levels) {
      for (int a = 0; a < kAxes; ++a) {
        if (e.pin == HeadWiring::kEnable[a] || e.pin == HeadWiring::kPwm[a]) {
          EXPECT_FALSE(e.state.active()) << pin_name(e.pin) << " active at instruction " << e.at.instruction;
        }
      }
    }
  }
}

TEST(Stm32Safety, TicksRaisedAtRandomInstructionsAreNeitherLostNorDoubled) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  Scenario s;
  s.external_tick = true;
  Machine m(*image, s);
  ASSERT_EQ(m.run_until_asleep(kBootTimeout_s).stop, RunResult::Stop::asleep) << "the image never waits for a tick";
  const Iwdg& wdg = m.soc().iwdg;
  const SystemControl& scs = m.soc().scs;
  uint64_t raised = 0;
  // Raises an update and runs until its interrupt has been taken and has returned.
  const auto raise = [&] {
    const uint64_t before = scs.entries(kTickException);
    m.raise_tim6_update(), ++raised;
    return m.run_instructions_until([&] { return scs.entries(kTickException) > before && !scs.active(kTickException); },
                                    1u << 16);
  };
  // One tick alone: its interrupt is taken once, and how long its control tick takes.
  ASSERT_TRUE(raise().ok());
  uint64_t start = m.instructions();
  ASSERT_EQ(m.run_until_asleep(1e-3).stop, RunResult::Stop::asleep);
  const uint64_t tick_instructions = m.instructions() - start;
  ASSERT_EQ(scs.entries(kTickException), 1u);
  auto rng = headkit::test::make_rng(19);
  int slept_through = 0, doubled = 0;
  constexpr int kTrials = 1500;
  for (int trial = 0; trial < kTrials; ++trial) {
    const uint64_t entries = scs.entries(kTickException), kicks = wdg.reloads();
    ASSERT_TRUE(raise().ok());
    // The next update lands anywhere in the control tick that follows or in the idle path
    // to WFI (never before this one's interrupt was taken: ticks are 16800 cycles apart).
    const uint64_t offset = std::uniform_int_distribution<uint64_t>(0, tick_instructions + 40)(rng);
    ASSERT_TRUE(m.run_instructions_until([&] { return m.asleep(); }, offset).ok());
    ASSERT_TRUE(raise().ok());
    ASSERT_EQ(m.run_until_asleep(1e-3).stop, RunResult::Stop::asleep);
    const uint64_t new_entries = scs.entries(kTickException) - entries, new_kicks = wdg.reloads() - kicks;
    if (new_entries > 2) ++doubled;
    if (new_kicks < 2) {
      ++slept_through;
      ASSERT_TRUE(raise().ok());  // wake it: the late tick runs now
      ASSERT_EQ(m.run_until_asleep(1e-3).stop, RunResult::Stop::asleep);
    }
  }
  EXPECT_EQ(doubled, 0) << "of " << kTrials << " pairs, TIM6's interrupt was taken more than once per update";
  EXPECT_EQ(slept_through, 0) << "of " << kTrials << " pairs, the main loop went to sleep with a tick not run";
  EXPECT_EQ(scs.entries(kTickException), raised);
  // And the firmware's own count, over the protocol. Frames are taken in when a tick wakes
  // the main loop, so the host's requests go with a few more ticks; the stats are made on
  // the wake that takes the request, before or after that wake's tick runs.
  HostLink host(m);
  const auto exchange = [&](const std::function<bool()>& answered) {
    for (int i = 0; i < 10; ++i) {
      if (!m.run_for(1e-3).ok()) return;  // what was sent reaches the host
      host.poll();
      if (answered() || !raise().ok() || m.run_until_asleep(1e-3).stop != RunResult::Stop::asleep) return;
    }
  };
  protocol::IdentifyRequest hello;
  hello.host_schema_hash = protocol::kSchemaHash;
  host.send_command(hello, protocol::kFlagSync);
  exchange([&] { return host.identify.has_value(); });
  ASSERT_TRUE(host.identify.has_value()) << "no identify reply";
  // The request is taken on the first wake after it is sent, before that wake's tick: the
  // count then is every tick raised before it. (The reply itself may take more than one
  // round of the exchange to arrive, so more ticks may be raised before the host has it.)
  const uint64_t raised_before_request = raised;
  host.send_command(protocol::StatsRequest{});
  exchange([&] { return host.stats.has_value(); });
  ASSERT_TRUE(host.stats.has_value()) << "no stats reply";
  EXPECT_GE(host.stats->ticks, raised_before_request) << "ticks were lost";
  EXPECT_LE(host.stats->ticks, raised) << "ticks were doubled";
}

TEST(Stm32Safety, OpeningTheEstopStopsThePwmInHardwareWithTheCpuStalled) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  DrivenHead head = driven_head(*image);
  ASSERT_TRUE(head.ok) << head.why;
  Machine& m = *head.machine;
  ASSERT_TRUE(pwm_active(m));
  m.set_cpu_stalled(true);
  m.set_estop(true);
  ASSERT_TRUE(m.run_for(1e-3).ok());
  EXPECT_FALSE(pwm_active(m)) << "the PWM runs on with the e-stop open and the CPU stalled";
  EXPECT_FALSE(m.soc().tim8.moe());
  for (PinId p : HeadWiring::kPwm) EXPECT_EQ(m.soc().pin(p).level, PinLevel::low) << pin_name(p) << " not driven low";
  // The CPU back: the firmware latches the e-stop (the core's e-stop brakes: EN high, PWM
  // low) and closing the contact again drives nothing until the host enables again.
  m.set_cpu_stalled(false);
  const size_t events = m.wiring().bridge_events().size();
  ASSERT_TRUE(m.run_for(5e-3).ok());
  m.set_estop(false);
  ASSERT_TRUE(m.run_for(0.05).ok());
  expect_no_drive_since(m, events);
  EXPECT_FALSE(pwm_active(m)) << "the PWM came back without a new enable";
}

TEST(Stm32Safety, ADebuggerHaltTakesThePwmOff) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  DrivenHead head = driven_head(*image);
  ASSERT_TRUE(head.ok) << head.why;
  Machine& m = *head.machine;
  ASSERT_TRUE(pwm_active(m));
  m.set_debug_halt(true);
  ASSERT_TRUE(m.run_for(2e-3).ok());
  EXPECT_FALSE(pwm_active(m)) << "TIM8 drives on through the halt (DBGMCU_APB2_FZ.DBG_TIM8_STOP)";
  m.set_debug_halt(false);
}

// A reversal with the old duty still in the compare register runs the old magnitude the
// other way for up to a PWM period (a current spike into the bridge): between two drives of
// opposite sign there must be a period with the PWM at zero (the bridge braking).
TEST(Stm32Safety, ADirectionReversalNeverRunsTheOldDutyTheOtherWay) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  auto rng = headkit::test::make_rng(29);
  Machine m(*image);
  HostLink host(m);
  std::string why;
  ASSERT_TRUE(start_homed_session(m, host, &why)) << why;
  double sign = 1;
  for (int i = 0; i < 12; ++i, sign = -sign) {
    const double amplitude = headkit::test::uniform(rng, 2, 15);
    const double target[3] = {sign * amplitude, -sign * amplitude, sign * amplitude};
    send_saccade(host, target);
    ASSERT_TRUE(m.run_for(headkit::test::uniform(rng, 5e-3, 40e-3)).ok());
  }
  int reversals = 0;
  BridgeInput last[kAxes];
  for (const BridgeEvent& e : m.wiring().bridge_events()) {
    const BridgeInput before = last[e.axis];
    last[e.axis] = e.input;
    if (before.mode != drive::Bridge::drive || e.input.mode != drive::Bridge::drive) continue;
    if ((before.duty > 0) == (e.input.duty > 0)) continue;
    ++reversals;
    ADD_FAILURE() << "axis " << e.axis << " went from duty " << before.duty << " straight to " << e.input.duty
                  << " at instruction " << e.at.instruction << " (" << m.where(e.at.pc) << ")";
  }
  EXPECT_EQ(reversals, 0);
}

class Stm32SafetyLsi : public testing::TestWithParam<double> {};

TEST_P(Stm32SafetyLsi, TheWatchdogResetsAHungImageWithinItsTimeoutAndItBootsAgainKnowingWhy) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  Scenario s;
  s.lsi_hz = GetParam();
  Machine m(*image, s);
  ASSERT_TRUE(boot_to_first_tick(m).has_value());
  ASSERT_TRUE(m.run_for(5e-3).ok());
  const Iwdg& w = m.soc().iwdg;
  const double timeout = iwdg::timeout_s(w.pr(), w.rlr(), s.lsi_hz);
  const double hung_at = m.time_s();
  m.set_cpu_stalled(true);  // hung: nothing reloads the watchdog any more
  ASSERT_TRUE(m.run_until([&] { return m.resets() > 0; }, 2 * timeout).ok());
  ASSERT_EQ(m.resets(), 1u) << "no reset within twice the watchdog's timeout";
  const double after = seconds_of_fs(m.last_reset()->time_fs) - hung_at;
  EXPECT_LE(after, timeout * 1.001);
  EXPECT_GE(after, timeout - seconds_of_fs(w.longest_gap_fs()) - 1e-6);
  EXPECT_TRUE(m.wiring().bridges_stopped()) << "the reset left a bridge driven";
  ASSERT_TRUE(m.run_until([&] { return m.soc().rcc.first_csr_read_at().has_value(); }, kBootTimeout_s).ok());
  EXPECT_NE(m.soc().rcc.flags_seen_by_first_csr_read() & reset_flag::kIwdg, 0u) << "IWDGRSTF after the reset";
}

INSTANTIATE_TEST_SUITE_P(Lsi, Stm32SafetyLsi, testing::Values(kLsiMin_hz, kLsiMax_hz),
                         [](const testing::TestParamInfo<double>& p) {
                           return std::to_string(static_cast<int>(p.param / 1000)) + "kHz";
                         });

}  // namespace
}  // namespace headkit::stm32emu
