// SPDX-License-Identifier: MIT
// The servo loops on the plant model, measured on the camera (load) side, where the eye
// looks: the saccade, overshoot and pursuit targets, the time-optimal comparison,
// and random moves that never leave the soft limits.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "headkit/plant/gearmotor_plant.hpp"
#include "headkit/shared/time_optimal.hpp"
#include "sim_driver.hpp"

namespace headkit::servo_test {
namespace {

struct SaccadeResult {
  double settle_ms, overshoot_deg, bound_ms;
};

// From a standstill at `from_deg`, a saccade of `amplitude_deg` on one axis; settle is
// the last time the load is farther than 0.05 deg from the target, within 300 ms.
SaccadeResult measure_saccade(int axis, double from_deg, double amplitude_deg) {
  SimDriver d;
  d.head.restart_with(axis, static_cast<float>(from_deg * kPi / 180));
  d.handshake();
  EXPECT_TRUE(d.enable_all());
  d.run_ms(20);
  double target[3] = {0, 0, 0};
  for (int a = 0; a < 3; ++a) target[a] = deg_of_rad(d.head.core().position_rad(a));
  target[axis] = from_deg + amplitude_deg;
  d.saccade(target[0], target[1], target[2]);
  double last_outside_ms = 0, overshoot = 0;
  const double sign = amplitude_deg > 0 ? 1 : -1;
  for (int i = 1; i <= 3000; ++i) {
    d.head.step();
    const double p = deg_of_rad(d.head.plant(axis).load_angle_rad());
    if (std::fabs(p - target[axis]) > 0.05) last_outside_ms = i * 0.1;
    overshoot = std::max(overshoot, sign * (p - target[axis]));
  }
  d.drain();
  EXPECT_TRUE(d.faults.empty());
  const auto gearmotor = axis == 0 ? drive::altitude_drive() : drive::azimuth_drive();
  const double bound_ms = 1e3 * drive::time_optimal_bound_s(drive::model_of(gearmotor),
                                                            static_cast<float>(std::fabs(amplitude_deg) * kPi / 180));
  return {last_outside_ms, overshoot, bound_ms};
}

TEST(Servo, SaccadesMeetTheMainSequenceTargetsOnEveryAxis) {
  for (int axis = 0; axis < 3; ++axis) {
    for (double amplitude : {10.0, -10.0, 20.0, -20.0}) {
      const SaccadeResult r = measure_saccade(axis, 0.0, amplitude);
      SCOPED_TRACE(testing::Message() << "axis " << axis << " amplitude " << amplitude);
      std::printf("saccade axis %d %+.0f deg: settle %.1f ms (bound %.1f, x%.2f), overshoot %.4f deg\n", axis,
                  amplitude, r.settle_ms, r.bound_ms, r.settle_ms / r.bound_ms, r.overshoot_deg);
      EXPECT_LE(r.settle_ms, std::fabs(amplitude) == 10 ? 50.0 : 70.0);
      EXPECT_LE(r.settle_ms, 1.25 * r.bound_ms);
      EXPECT_LE(r.overshoot_deg, 0.1);
      EXPECT_GT(r.settle_ms, r.bound_ms);  // nothing beats the plant's own limit
    }
  }
}

TEST(Servo, RandomSaccadesSettleAndStayWithinTheBound) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> start(-25, 25), amp(2, 30);
  for (int i = 0; i < 12; ++i) {
    const int axis = i % 3;
    const double from = start(rng);
    const double a = from > 0 ? -amp(rng) : amp(rng);  // toward the middle: inside the limits
    const SaccadeResult r = measure_saccade(axis, from, a);
    SCOPED_TRACE(testing::Message() << "axis " << axis << " from " << from << " by " << a);
    EXPECT_LE(r.settle_ms, 1.25 * r.bound_ms + 2.0);
    EXPECT_LE(r.overshoot_deg, 0.1);
  }
}

// A 30 deg/s peak sinusoid streamed every `period_ms` (1 kHz by default) with velocity
// and apply-at time, as a host does for smooth pursuit: RMS error of the camera against
// the target after 0.5 s.
double pursuit_rms_deg(int axis, double peak_dps, double frequency_hz, int period_ms = 1) {
  SimDriver d;
  d.handshake();
  EXPECT_TRUE(d.enable_all());
  d.run_ms(10);
  const double w = 2 * kPi * frequency_hz, amplitude = peak_dps / w;
  double sum = 0;
  int n = 0;
  const double t0 = d.head.time_s();
  for (int ms = 0; ms < 3000; ++ms) {
    const double t = d.head.time_s() - t0;
    if (ms % period_ms == 0) d.pursue(axis, amplitude * std::sin(w * t), peak_dps * std::cos(w * t));
    for (int k = 0; k < 10; ++k) {
      d.head.step();
      const double tk = d.head.time_s() - t0;
      if (tk > 0.5) {
        const double e = deg_of_rad(d.head.plant(axis).load_angle_rad()) - amplitude * std::sin(w * tk);
        sum += e * e;
        ++n;
      }
    }
    d.drain();
  }
  EXPECT_EQ(d.head.core().state(axis), AxisState::tracking);
  return std::sqrt(sum / n);
}

// Streamed at a camera's 50 Hz, the firmware follows the target between updates along
// its velocity and the acceleration of successive velocities.
TEST(Servo, PursuitStreamedAt50HzIsFollowedBetweenUpdates) {
  for (int axis = 0; axis < 3; ++axis) {
    const double rms = pursuit_rms_deg(axis, 30.0, 2.0, 20);
    std::printf("pursuit axis %d at 2 Hz, streamed at 50 Hz: RMS %.4f deg\n", axis, rms);
    EXPECT_LE(rms, 0.015) << "axis " << axis;
  }
}

TEST(Servo, PursuitOfA30DegPerSecondSinusoid) {
  for (int axis = 0; axis < 3; ++axis) {
    for (double f : {0.5, 2.0}) {
      const double rms = pursuit_rms_deg(axis, 30.0, f);
      SCOPED_TRACE(testing::Message() << "axis " << axis << " f " << f);
      std::printf("pursuit axis %d at %.1f Hz: RMS %.4f deg\n", axis, f, rms);
      EXPECT_LE(rms, 0.05);
      EXPECT_GT(rms, 0.0);
    }
  }
}

TEST(Servo, RandomTargetsNeverTakeAnAxisPastItsSoftLimits) {
  SimDriver d;
  d.handshake();
  ASSERT_TRUE(d.enable_all());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> target(-60, 60);
  double worst_excess = -1e9;
  for (int i = 0; i < 60; ++i) {
    d.saccade(target(rng), target(rng), target(rng));
    for (int k = 0; k < 400; ++k) {  // 40 ms: new targets land mid-flight
      d.head.step();
      for (int a = 0; a < 3; ++a) {
        const auto& soft = d.head.core().axis_config(a).soft;
        const double p = d.head.plant(a).load_angle_rad();
        worst_excess = std::max({worst_excess, p - soft.max_rad, soft.min_rad - p});
      }
    }
    d.drain();
  }
  EXPECT_LE(worst_excess, 0.0) << deg_of_rad(worst_excess) << " deg beyond a limit";
}

}  // namespace
}  // namespace headkit::servo_test
