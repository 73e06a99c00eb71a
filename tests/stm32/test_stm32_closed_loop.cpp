// SPDX-License-Identifier: MIT
// The flashed image end to end on the emulator, in closed loop: protocol frames (built
// with protocol/'s codec, as the host's session builds them) go through the modelled
// USART1 receiver and DMA at 921,600 baud and are answered; the PWM compare registers and
// the direction and enable pins drive the three plant models; the plants drive the encoder
// timers, their index captures and the home switches; and once homed every axis settles
// where the host asked.
#include <gtest/gtest.h>

#include <cmath>

#include "headkit/protocol/units.hpp"
#include "seeded_rng.hpp"
#include "stm32_boot_fixture.hpp"

namespace headkit::stm32emu {
namespace {

using namespace test;

// Where "settled" is: the camera (the load side, through the gearhead's lost motion) within
// 0.05 deg of the target and turning slower than 1 deg/s, 0.4 s after the command.
constexpr double kSettleTolerance_deg = 0.05;
constexpr double kSettledSpeed_deg_s = 1.0;
constexpr double kSettleTime_s = 0.4;
constexpr double kRestWindow_s = 0.02;  // the last 20 ms of it: the mean speed there

double load_deg(const Machine& m, int axis) { return m.wiring().plant(axis).load_angle_rad() * 180.0 / M_PI; }

TEST(Stm32ClosedLoop, IdentifyIsAnsweredOverTheModelledUsartAndDma) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  Machine m(*image);
  HostLink host(m);
  ASSERT_TRUE(boot_to_first_tick(m).has_value());
  ASSERT_TRUE(host.handshake()) << "frames in: " << host.counters().frames << ", bad CRC " << host.counters().bad_crc
                                << "; bytes garbled to the host " << m.wiring().bytes_garbled_to_host()
                                << ", bytes no USART heard " << m.wiring().bytes_nobody_heard();
  EXPECT_EQ(host.identify->axis_count, 3);
  EXPECT_EQ(host.identify->schema_hash, protocol::kSchemaHash);
  EXPECT_EQ(host.identify->loop_rate_hz, 10000u);
}

// From a random power-up angle: enabled and homed (the encoders are incremental), then a
// saccade.
TEST(Stm32ClosedLoop, AfterHomingASaccadeIsAnsweredAndEveryAxisSettlesWhereTheHostAsked) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  auto rng = headkit::test::make_rng(23);
  for (int trial = 0; trial < 3; ++trial) {
    Scenario s;
    s.start_seed = rng();
    Machine m(*image, s);
    HostLink host(m);
    std::string why;
    ASSERT_TRUE(start_homed_session(m, host, &why)) << why;
    const double target[3] = {headkit::test::uniform(rng, -20, 20), headkit::test::uniform(rng, -20, 20),
                              headkit::test::uniform(rng, -20, 20)};
    send_saccade(host, target);
    ASSERT_TRUE(m.run_for(kSettleTime_s - kRestWindow_s).ok());
    double before_deg[kAxes];
    for (int a = 0; a < kAxes; ++a) before_deg[a] = load_deg(m, a);
    ASSERT_TRUE(m.run_for(kRestWindow_s).ok());
    host.poll();
    EXPECT_TRUE(host.faults.empty()) << "fault code " << int(host.faults.front().code) << " on axis "
                                     << int(host.faults.front().axis);
    for (int a = 0; a < kAxes; ++a) {
      EXPECT_NEAR(load_deg(m, a), target[a], kSettleTolerance_deg) << "axis " << a;
      // At rest: its mean speed over the window (the load rattles inside the gear's lost
      // motion, without friction of its own, so one instant's speed says little: 1.19 deg/s
      // once, at rest within 0.05 deg).
      EXPECT_LT(std::fabs(load_deg(m, a) - before_deg[a]) / kRestWindow_s, kSettledSpeed_deg_s) << "axis " << a;
    }
  }
}

TEST(Stm32ClosedLoop, ANewBoardRefusesToCloseALoopUntilItsWiringIsConfirmed) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  Machine m(*image);
  HostLink host(m);
  ASSERT_TRUE(boot_to_first_tick(m).has_value());
  ASSERT_TRUE(host.handshake());
  protocol::Enable e;
  e.axis_mask = protocol::kAllAxesMask;
  const uint16_t refused = host.send_command(e);
  EXPECT_FALSE(host.await_answer(refused, protocol::Enable::kId, HostLink::kDefaultTimeout_s));
  EXPECT_EQ(host.nak_reason(refused), protocol::NakReason::wiring_unconfirmed);
  ASSERT_TRUE(m.run_for(0.01).ok());
  for (int a = 0; a < kAxes; ++a) EXPECT_NE(m.wiring().bridge(a).mode, drive::Bridge::drive) << "axis " << a;
  ASSERT_TRUE(confirm_wiring(host));
  EXPECT_TRUE(host.call(e));
}

// Bring-up's pulse on the real image: a positive voltage on a disabled axis turns the
// emulated head's joint its positive way, the encoder counts up, and the axis ends braked
// at rest with nothing driven.
TEST(Stm32ClosedLoop, ABringUpPulseShowsWhichWayTheEncoderCountsAndEndsAtRest) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  for (int axis = 0; axis < kAxes; ++axis) {
    Scenario s;
    s.start_deg = {{-10.0, 10.0, -10.0}};  // the pulse's travel clear of the stops
    Machine m(*image, s);
    HostLink host(m);
    ASSERT_TRUE(boot_to_first_tick(m).has_value());
    ASSERT_TRUE(host.handshake());
    const double start_deg = load_deg(m, axis);
    protocol::OpenLoopPulse p;
    p.axis = static_cast<uint8_t>(axis);
    p.volts = 1.5f;
    p.duration_ms = 30;
    p.max_travel = protocol::steps_of_deg(5.0);
    ASSERT_TRUE(host.call(p)) << "axis " << axis;
    const RunResult r = m.run_until(
        [&] {
          host.poll();
          return !host.pulses.empty();
        },
        1.0);
    ASSERT_TRUE(r.ok()) << r.error;
    ASSERT_EQ(host.pulses.size(), 1u);
    const protocol::PulseReport& report = host.pulses.front();
    EXPECT_EQ(report.axis, axis);
    EXPECT_EQ(report.ended, static_cast<uint8_t>(protocol::PulseEnding::completed));
    EXPECT_GT(report.raw_counts, 0) << "axis " << axis;
    EXPECT_NEAR(report.volt_seconds, 1.5 * 0.030, 1e-4);
    EXPECT_GT(load_deg(m, axis), start_deg) << "axis " << axis;
    EXPECT_LT(std::fabs(m.wiring().plant(axis).load_velocity_rad_s() * 180.0 / M_PI), kSettledSpeed_deg_s);
    EXPECT_NE(m.wiring().bridge(axis).mode, drive::Bridge::drive);
  }
}

TEST(Stm32ClosedLoop, StatsReportTheResetCauseTheStackUsedAndTheBrownOutThreshold) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  Scenario s;
  s.reset_flags = reset_flag::kIwdg | reset_flag::kPin;
  s.option_bytes = kFactoryOptionBytes & ~(3u << 2);  // BOR_LEV 00: level 3
  Machine m(*image, s);
  HostLink host(m);
  ASSERT_TRUE(boot_to_first_tick(m).has_value());
  ASSERT_TRUE(host.handshake());
  const auto stats = host.request_stats();
  ASSERT_TRUE(stats.has_value());
  EXPECT_EQ(stats->reset_cause, static_cast<uint8_t>(protocol::ResetCause::independent_watchdog));
  EXPECT_EQ(stats->stack_size_bytes, 4096u);
  EXPECT_GT(stats->stack_used_bytes, 0u);
  EXPECT_LT(stats->stack_used_bytes, stats->stack_size_bytes);
  EXPECT_EQ(stats->brown_out_threshold_mV, 2700);
}

TEST(Stm32ClosedLoop, TelemetryReportsThePositionsTheEncodersCounted) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  Machine m(*image);
  HostLink host(m);
  std::string why;
  ASSERT_TRUE(start_homed_session(m, host, &why)) << why;
  protocol::TelemetryRequest t;
  t.rate_hz = 500;
  ASSERT_TRUE(host.call(t));
  const double target[3] = {5, -5, 12};
  send_saccade(host, target);
  ASSERT_TRUE(m.run_for(kSettleTime_s).ok());
  host.poll();
  ASSERT_GT(host.telemetry.size(), 100u) << "500 Hz for 0.4 s";
  const protocol::Telemetry& last = host.telemetry.back();
  for (int a = 0; a < kAxes; ++a) {
    // The firmware's position is the motor's (encoder) side: within the lost motion of the camera's.
    EXPECT_NEAR(protocol::deg_of_steps(last.position[a]), target[a], 0.1) << "axis " << a;
  }
}

// The receive ring is a circular DMA buffer; at each wrap NDTR reads 0 for an instant. With
// every first read after a wrap returning 0, more than three rings' worth of commands are
// each answered once, none lost, none replayed.
TEST(Stm32ClosedLoop, TheReceiveRingWrapsWithNdtrReadingZeroAndNoFrameIsLostOrReplayed) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  Scenario s;
  s.dma_ndtr_zero_at_wrap = true;
  Machine m(*image, s);
  HostLink host(m);
  ASSERT_TRUE(boot_to_first_tick(m).has_value());
  ASSERT_TRUE(host.handshake());
  // In bursts of eight (the receive window), each burst answered before the next: ~18 bytes
  // a ping, so the 120 go four times round a 512-byte ring while the answers (longer than
  // the pings) never back up in the transmit ring.
  constexpr int kPings = 120, kBurst = 8;
  for (int sent = 0; sent < kPings; sent += kBurst) {
    std::vector<uint16_t> burst;
    for (int i = 0; i < kBurst; ++i) burst.push_back(host.send_command(protocol::Ping{}));
    const auto answered = [&] {
      host.poll();
      size_t n = 0;
      for (uint16_t q : burst) {
        for (const protocol::Ack& a : host.acks) n += a.sequence == q && a.message_id == protocol::Ping::kId;
      }
      return n >= burst.size();
    };
    ASSERT_TRUE(m.run_until(answered, 0.02).ok());
    ASSERT_TRUE(answered()) << "a ping of the burst from " << burst.front() << " was not acknowledged";
  }
  const auto stats = host.request_stats();
  ASSERT_TRUE(stats.has_value());
  EXPECT_EQ(stats->duplicates, 0u) << "frames were replayed from the ring";
  EXPECT_EQ(stats->rx_bad_crc + stats->rx_bad_stuffing + stats->rx_too_long + stats->rx_too_short, 0u);
  EXPECT_GE(stats->rx_frames, static_cast<uint32_t>(kPings + 1));
}

// DWT's cycle counter wraps every 25.6 s at 168 MHz: the loop-time clock built on it must not
// see a wrap as a 204 ms tick (an overrun the control tick never had).
TEST(Stm32ClosedLoop, TheCycleCounterWrappingCountsNoOverrun) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  Machine m(*image);
  HostLink host(m);
  std::string why;
  ASSERT_TRUE(start_session(m, host, &why)) << why;
  ASSERT_TRUE(host.request_stats().has_value());  // the loop-time maximum restarts from here
  // As a debugger would, between two ticks: the counter 5 ms before its wrap.
  ASSERT_EQ(m.run_until_asleep(1e-3).stop, RunResult::Stop::asleep);
  constexpr uint32_t kCyclesBeforeWrap = 168000 * 5;
  ASSERT_EQ(m.soc().write(kDwtBase + dwt::kCyccnt, 4, 0u - kCyclesBeforeWrap, false), BusResult::ok);
  ASSERT_TRUE(m.run_for(0.02).ok());
  const auto stats = host.request_stats();
  ASSERT_TRUE(stats.has_value());
  EXPECT_EQ(stats->overruns, 0u);
  EXPECT_LT(stats->loop_time_max_ns, 100000u) << "a control tick longer than its 100 us period";
}

}  // namespace
}  // namespace headkit::stm32emu
