// SPDX-License-Identifier: MIT
// The gain bounds of headkit/firmware/gain_bounds.hpp, as properties: any gains the head accepts
// keep every axis stable on the plant (random gains across the whole accepted region,
// its corners included: a step each way comes to rest with no fault, within 1.5 deg of its
// target even at the softest corner with no integrator), and any gain outside them is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "headkit/firmware/gain_bounds.hpp"
#include "sim_driver.hpp"

namespace headkit::servo_test {
namespace {

using firmware::AxisGains;

int32_t q16(double v) { return static_cast<int32_t>(std::lround(v * 65536.0)); }

SetGains message_of(int axis, const AxisGains& g) {
  SetGains m;
  m.axis = static_cast<uint8_t>(axis);
  m.position_kp = q16(g.position_kp_per_s);
  m.velocity_kp = q16(g.velocity_kp_Nms);
  m.velocity_ki = q16(g.velocity_ki_Nm_per_rad);
  m.acceleration_ff = q16(g.acceleration_ff);
  m.integrator_limit = q16(g.integrator_limit_Nm);
  return m;
}

// Gains inside the bounds, a fraction `at` of the way across each range (0 or 1: a
// corner), shrunk by a hair so Q16 rounding keeps them inside.
AxisGains gains_at(const firmware::AxisConfig& c, const firmware::GainBounds& b, const double at[5]) {
  const double shrink = 1e-3;
  auto across = [&](double lo, double hi, double f) { return lo + (hi - lo) * (shrink + (1 - 2 * shrink) * f); };
  const double w_v = across(b.min_velocity_bandwidth_rad_s, b.max_velocity_bandwidth_rad_s, at[0]);
  AxisGains g{};
  g.velocity_kp_Nms = static_cast<float>(w_v * c.model.inertia_kgm2);
  g.position_kp_per_s = static_cast<float>(across(w_v / 20, w_v / 2, at[1]));
  g.velocity_ki_Nm_per_rad = static_cast<float>(across(0, g.velocity_kp_Nms * w_v / 4, at[2]));
  g.acceleration_ff = static_cast<float>(across(0, 2, at[3]));
  g.integrator_limit_Nm = static_cast<float>(across(0, c.model.max_torque_Nm(), at[4]));
  return g;
}

TEST(GainBounds, EveryAcceptedGainKeepsEveryAxisStable) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0, 1);
  int tried = 0;
  double worst_error_deg = 0, worst_band_deg = 0;
  for (int trial = 0; trial < 120; ++trial) {
    SimDriver d;
    d.handshake();
    ASSERT_TRUE(d.enable_all());
    const int axis = trial % 3;
    const auto& c = d.head.core().config().axes[axis];
    const auto b = firmware::gain_bounds(c.observer_bandwidth_rad_s, d.head.core().config().loop_rate_hz);
    double at[5];
    for (double& f : at) f = trial < 64 ? ((trial >> (&f - at)) & 1) : unit(rng);  // the 32 corners twice, then random
    const AxisGains g = gains_at(c, b, at);
    ASSERT_TRUE(d.command(message_of(axis, g))) << "trial " << trial;
    ++tried;
    for (double target : {20.0, -20.0, 0.0}) {
      AxisTargets t;
      t.angle[axis] = steps_of_deg(target);
      d.setpoint(t);
      for (int i = 0; i < 10; ++i) d.command(Ping{}), d.run_ms(100);
      // Then the last 200 ms: at rest means inside a band (a hunt in the lost motion is
      // a few hundredths of a degree).
      double lo = 1e9, hi = -1e9;
      d.each_tick = [&] {
        const double p = deg_of_rad(d.head.plant(axis).load_angle_rad());
        lo = std::min(lo, p), hi = std::max(hi, p);
      };
      d.command(Ping{}), d.run_ms(100), d.command(Ping{}), d.run_ms(100);
      d.each_tick = nullptr;
      worst_band_deg = std::max(worst_band_deg, hi - lo);
      EXPECT_LT(hi - lo, 0.05) << "trial " << trial;
      EXPECT_EQ(d.head.core().faults(), 0)
          << "trial " << trial << " target " << target << " gains kp " << g.position_kp_per_s << " kv "
          << g.velocity_kp_Nms << " ki " << g.velocity_ki_Nm_per_rad << " ff " << g.acceleration_ff;
      const double error_deg = std::fabs(deg_of_rad(d.head.plant(axis).load_angle_rad()) - target);
      worst_error_deg = std::max(worst_error_deg, error_deg);
      EXPECT_LT(error_deg, 1.5) << "trial " << trial;  // the softest corner, no integrator: 1.2 deg
    }
  }
  EXPECT_EQ(tried, 120);
  std::printf("gain bounds: %d gain sets, worst error at rest %.3f deg, widest hunt at rest %.4f deg\n", tried,
              worst_error_deg, worst_band_deg);
}

TEST(GainBounds, EveryGainOutsideTheBoundsIsRefusedNamingNothingElse) {
  SimDriver d;
  d.handshake();
  ASSERT_TRUE(d.enable_all());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int trial = 0; trial < 300; ++trial) {
    const int axis = trial % 3;
    const auto& c = d.head.core().config().axes[axis];
    const auto b = firmware::gain_bounds(c.observer_bandwidth_rad_s, d.head.core().config().loop_rate_hz);
    double at[5];
    for (double& f : at) f = unit(rng);
    AxisGains g = gains_at(c, b, at);
    // One field pushed out of its range, by 1 % to 1000x.
    const double out = 1.01 + unit(rng) * 1000;
    const float w_v = g.velocity_kp_Nms / c.model.inertia_kgm2;
    switch (trial % 6) {
      case 0:
        g.velocity_kp_Nms = static_cast<float>(b.max_velocity_bandwidth_rad_s * c.model.inertia_kgm2 * out);
        break;
      case 1:
        g.velocity_kp_Nms = static_cast<float>(b.min_velocity_bandwidth_rad_s * c.model.inertia_kgm2 / out);
        break;
      case 2: g.position_kp_per_s = static_cast<float>(w_v / 2 * out); break;
      case 3: g.velocity_ki_Nm_per_rad = static_cast<float>(g.velocity_kp_Nms * w_v / 4 * out); break;
      case 4: g.acceleration_ff = static_cast<float>(2 * out); break;
      case 5: g.integrator_limit_Nm = static_cast<float>(c.model.max_torque_Nm() * out); break;
    }
    if (g.position_kp_per_s * 65536.0 > 2147483647.0) continue;  // the wire cannot carry it
    EXPECT_EQ(firmware::check_gains(g, c.model, b) != firmware::GainField::none, true) << trial;
    EXPECT_FALSE(d.command(message_of(axis, g))) << "trial " << trial;
    EXPECT_EQ(d.last_nak.reason, static_cast<uint8_t>(NakReason::out_of_range));
  }
}

}  // namespace
}  // namespace headkit::servo_test
