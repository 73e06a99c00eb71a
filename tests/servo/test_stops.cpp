// SPDX-License-Identifier: MIT
// Issue 11's findings as fixed cases: every stop stops (a controlled deceleration, then
// hold, release or brake), pursuit brakes ahead of a soft limit, limits and gains are
// taken only when they are safe. Each case watches the plant's true joint angle (what
// the camera sees) every tick and bounds how far it ever goes past a soft limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim_driver.hpp"

namespace headkit::servo_test {
namespace {

// The promise this suite and the randomised one hold the firmware to.
constexpr double kMaxExcursion_deg = 0.5;

struct ExcursionWatch {
  double worst_deg[3] = {0, 0, 0};
  void attach(SimDriver& d) {
    d.each_tick = [this, &d] {
      for (int a = 0; a < 3; ++a) {
        const auto& soft = d.head.core().config().axes[a].soft;
        const double p = d.head.plant(a).load_angle_rad();
        const double beyond = std::max(p - soft.max_rad, soft.min_rad - p);
        worst_deg[a] = std::max(worst_deg[a], deg_of_rad(beyond));
      }
    };
  }
  double worst() const { return std::max({worst_deg[0], worst_deg[1], worst_deg[2]}); }
};

SimDriver enabled_head() {
  SimDriver d;
  d.handshake();
  EXPECT_TRUE(d.enable_all());
  return d;
}

// `headkit move 38 38 -38` then `headkit stop` ~20 ms later left the axes at 63-183 deg.
TEST(Stops, AnEStopInMidSaccadeDeceleratesEveryAxisToRestInsideItsLimitsThenBrakes) {
  for (double after_ms : {2.0, 10.0, 20.0, 30.0, 45.0}) {
    SimDriver d = enabled_head();
    ExcursionWatch watch;
    watch.attach(d);
    d.saccade(-38, -38, 38);
    d.run_ms(200);
    d.saccade(38, 38, -38);
    d.run_ms(after_ms);
    ASSERT_TRUE(d.command(EStop{}));
    d.run_ms(100);
    for (int a = 0; a < 3; ++a) EXPECT_EQ(d.head.core().state(a), AxisState::estop) << a;
    EXPECT_TRUE(d.unpowered_at_rest()) << after_ms;
    EXPECT_LE(watch.worst(), kMaxExcursion_deg) << after_ms;
    d.run_ms(500);  // braked: it stays where it stopped
    EXPECT_TRUE(d.unpowered_at_rest());
  }
}

TEST(Stops, ADisableInMidSaccadeBringsTheAxisToRestBeforeReleasingTheBridge) {
  for (double after_ms : {5.0, 20.0, 40.0}) {
    SimDriver d = enabled_head();
    ExcursionWatch watch;
    watch.attach(d);
    d.saccade(0, -38, 0);
    d.run_ms(200);
    d.saccade(0, 38, 0);
    d.run_ms(after_ms);
    Disable off;
    off.axis_mask = 2;
    ASSERT_TRUE(d.command(off));
    EXPECT_EQ(d.head.core().state(1), AxisState::stopping);
    EXPECT_EQ(d.head.bridge(1), firmware::Bridge::drive);
    d.run_ms(100);
    EXPECT_EQ(d.head.core().state(1), AxisState::disabled);
    EXPECT_EQ(d.head.bridge(1), firmware::Bridge::off);
    EXPECT_LT(std::fabs(d.head.plant(1).load_velocity_rad_s()), 5e-3);
    EXPECT_LE(watch.worst(), kMaxExcursion_deg) << after_ms;
  }
}

// The e-stop input mid-saccade: the same category-1 stop.
TEST(Stops, TheEStopInputInMidSaccadeStopsInsideTheLimits) {
  SimDriver d = enabled_head();
  ExcursionWatch watch;
  watch.attach(d);
  d.saccade(-44, -39, 39);
  d.run_ms(300);
  d.saccade(44, 39, -39);
  d.run_ms(25);
  d.head.set_estop(true);
  d.run_ms(100);
  EXPECT_TRUE(d.unpowered_at_rest());
  EXPECT_LE(watch.worst(), kMaxExcursion_deg);
}

// A fault on one axis (its encoder frozen mid-saccade) brakes that axis at once and stops
// the others under control; all of them end at rest, unpowered.
TEST(Stops, AFaultOnOneAxisBrakesItAndStopsTheHealthyOnesInsideTheirLimits) {
  SimDriver d = enabled_head();
  ExcursionWatch watch;
  watch.attach(d);
  d.saccade(0, -38, 38);
  d.run_ms(200);
  d.saccade(30, 38, -38);
  d.run_ms(15);
  d.head.plant(0).freeze_encoder();
  d.run_ms(200);
  EXPECT_EQ(d.head.bridge(0), firmware::Bridge::brake);
  EXPECT_TRUE(d.unpowered_at_rest());
  EXPECT_LE(std::max(watch.worst_deg[1], watch.worst_deg[2]), kMaxExcursion_deg);
}

// Pursuit toward +40 deg: at 100 deg/s it overshot by 0.13 deg, 400 deg/s by 2.0, 600
// deg/s faulted and coasted to 87 deg, 800 deg/s passed 180 deg.
TEST(Stops, PursuitAtAnySpeedBrakesAheadOfTheLimitAndArrivesAtRest) {
  for (double speed_dps : {100.0, 300.0, 400.0, 600.0, 800.0, 2000.0, 20000.0}) {
    SimDriver d = enabled_head();
    ExcursionWatch watch;
    watch.attach(d);
    // A target sweeping from 0 toward and past +40 deg, streamed at 200 Hz.
    for (int k = 0; k < 400; ++k) {
      const double t_s = k * 0.005;
      d.pursue(1, std::min(40.0, speed_dps * t_s), speed_dps);
      d.run_ms(5);
    }
    EXPECT_LE(watch.worst_deg[1], kMaxExcursion_deg) << speed_dps;
    EXPECT_EQ(d.head.core().faults() & ~fault_bit(FaultCode::target_rejected), 0) << speed_dps;
    EXPECT_NEAR(deg_of_rad(d.head.plant(1).load_angle_rad()), 40.0, 0.05) << speed_dps;
  }
}

// A streamed velocity beyond anything the axis can do is bounded by its maximum.
TEST(Stops, AStreamedVelocityBeyondTheAxisMaximumIsBounded) {
  SimDriver d = enabled_head();
  d.pursue(1, 0, 1e6);
  d.run_ms(1);
  const float vmax = d.head.core().axis_config(1).motion.max_velocity;
  for (int i = 0; i < 200; ++i) {
    d.run_ms(0.1);
    EXPECT_LE(std::fabs(d.head.core().reference(1).velocity_rad_s), vmax * 1.0001f);
  }
}

// set_limits accepted mid-saccade ran a slow saccade to 12.6-13.7 deg with a +-10 deg
// limit, and a fast one to 164.8 deg.
TEST(Stops, LimitsThatTheMotionUnderWayWouldBreakAreRefused) {
  SimDriver d = enabled_head();
  ExcursionWatch watch;
  watch.attach(d);
  SetTrajectory slow;
  slow.axis = 1;
  slow.max_velocity = protocol::steps_per_ms_of_dps(30.0);
  slow.max_acceleration = protocol::steps_per_ms2_of_dps2(500.0);
  ASSERT_TRUE(d.command(slow));
  d.saccade(0, 30, 0);
  d.run_ms(100);
  const SetLimits narrow = SimDriver::limits_deg(1, -10, 10);
  EXPECT_FALSE(d.command(narrow));
  EXPECT_EQ(d.last_nak.reason, static_cast<uint8_t>(NakReason::beyond_limits));
  for (int i = 0; i < 15; ++i) d.command(Ping{}), d.run_ms(100);  // the host stays
  EXPECT_NEAR(deg_of_rad(d.head.plant(1).load_angle_rad()), 30.0, 0.05);
  // At rest inside them, the same limits are taken, and a saccade beyond is refused.
  d.saccade(0, 5, 0);
  for (int i = 0; i < 15; ++i) d.command(Ping{}), d.run_ms(100);
  EXPECT_TRUE(d.command(narrow));
  d.saccade(0, 20, 0);
  d.run_ms(200);
  EXPECT_NEAR(deg_of_rad(d.head.plant(1).load_angle_rad()), 5.0, 0.05);
}

// Every Q16 gain at its maximum took an azimuth 1.09 deg past its limit with no fault.
TEST(Stops, GainsOutsideTheModelsStabilityBoundsAreRefused) {
  SimDriver d = enabled_head();
  SetGains g;
  g.axis = 1;
  g.position_kp = g.velocity_kp = g.velocity_ki = g.integrator_limit = 0x7FFFFFFF;
  g.acceleration_ff = 1 << 16;
  EXPECT_FALSE(d.command(g));
  EXPECT_EQ(d.last_nak.reason, static_cast<uint8_t>(NakReason::out_of_range));
  SetGains zero;
  zero.axis = 1;
  EXPECT_FALSE(d.command(zero));
  // The shipped tuning is inside the bounds.
  const auto& shipped = d.head.core().axis_config(1).gains;
  SetGains same;
  same.axis = 1;
  same.position_kp = static_cast<int32_t>(shipped.position_kp_per_s * 65536.0f);
  same.velocity_kp = static_cast<int32_t>(shipped.velocity_kp_Nms * 65536.0f);
  same.velocity_ki = static_cast<int32_t>(shipped.velocity_ki_Nm_per_rad * 65536.0f);
  same.acceleration_ff = 1 << 16;
  same.integrator_limit = static_cast<int32_t>(shipped.integrator_limit_Nm * 65536.0f);
  EXPECT_TRUE(d.command(same));
}

// An encoder wired backwards (A and B swapped) turns the loop's feedback positive: the
// axis runs away from where the loop pushes it. The drive check sees the speed change
// the wrong way within its 5 ms window and brakes the axis.
TEST(Stops, AnEncoderWiredBackwardsIsFoundWithinMillisecondsAndBraked) {
  SimDriver d;
  d.handshake();
  ASSERT_TRUE(d.enable_all());
  d.head.plant(2).reverse_encoder();
  d.saccade(0, 0, 10);
  double found_ms = -1;
  const double start_s = d.head.time_s();
  d.each_tick = [&] {
    if (found_ms < 0 && d.head.core().state(2) == AxisState::fault) found_ms = (d.head.time_s() - start_s) * 1e3;
  };
  d.run_ms(300);
  EXPECT_TRUE(d.head.core().faults() & fault_bit(FaultCode::stall));
  EXPECT_GT(found_ms, 0);
  EXPECT_LT(found_ms, 15);
  EXPECT_EQ(d.head.bridge(2), firmware::Bridge::brake);
  EXPECT_TRUE(d.unpowered_at_rest());
  EXPECT_LT(std::fabs(deg_of_rad(d.head.plant(2).load_angle_rad())), 2.0);
}

// Found by the noisy-link test: a stream ending with a target at rest (velocity 0) was
// extrapolated on at the deceleration that stopped it, and the axis ran 3.6 deg past
// where the stream ended before the pursuit timed out.
TEST(Stops, APursuitStreamThatEndsAtRestEndsWhereItStopped) {
  SimDriver d = enabled_head();
  d.saccade(0, 10, 0);
  d.run_ms(300);
  for (int k = 0; k <= 50; ++k) {
    d.pursue(1, 10 - 20 * k * 0.01, k < 50 ? -20 : 0);  // 20 deg/s down to 0 deg, then at rest there
    d.run_ms(10);
  }
  d.run_ms(200);
  EXPECT_EQ(d.head.core().state(1), AxisState::holding);
  EXPECT_NEAR(deg_of_rad(d.head.plant(1).load_angle_rad()), 0.0, 0.05);
}

}  // namespace
}  // namespace headkit::servo_test
