// SPDX-License-Identifier: MIT
// The drive model the firmware runs on and the host computes figures from: the joint-side
// model of a gearmotor, the tuning rule, the saccade limits, the time-optimal bounds, and
// the libm-free square root they use.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "headkit/shared/drive_model.hpp"
#include "headkit/shared/float_math.hpp"
#include "headkit/shared/time_optimal.hpp"
#include "seeded_rng.hpp"

namespace headkit::drive {
namespace {

int32_t ulps_apart(float a, float b) {
  int32_t ia, ib;
  std::memcpy(&ia, &a, 4);
  std::memcpy(&ib, &b, 4);
  return std::abs(ia - ib);
}

TEST(FloatMath, SquareRootIsWithinTwoUlpOverTheFloatRange) {
  auto rng = test::make_rng(301);
  int worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const float v = static_cast<float>(std::pow(10.0, test::uniform(rng, -37, 38)));
    worst = std::max(worst, ulps_apart(fx::sqrt_f(v), std::sqrt(v)));
  }
  EXPECT_LE(worst, 2);
  for (float v : {1.0f, 4.0f, 2.0f, 1e-30f, 3.3e38f, 1.17549435e-38f})
    EXPECT_LE(ulps_apart(fx::sqrt_f(v), std::sqrt(v)), 2) << v;
}

TEST(FloatMath, SquareRootOfNothingNegativeOrNanIsZeroAndOfInfinityInfinity) {
  EXPECT_EQ(fx::sqrt_f(0.0f), 0.0f);
  EXPECT_EQ(fx::sqrt_f(-4.0f), 0.0f);
  EXPECT_EQ(fx::sqrt_f(std::nanf("")), 0.0f);
  EXPECT_EQ(fx::sqrt_f(INFINITY), INFINITY);
  static_assert(fx::sqrt_f(16.0f) == 4.0f, "constexpr");
}

// The model by its definition (the joint side of a gearbox of ratio n and efficiency e).
TEST(DriveModel, TheJointSideModelIsTheGearmotorThroughItsGearbox) {
  const GearmotorData d = azimuth_drive();
  const AxisModel m = model_of(d);
  const double n = d.gear_ratio;
  EXPECT_FLOAT_EQ(m.inertia_kgm2, static_cast<float>(d.rotor_inertia_kgm2 * n * n + d.load_inertia_kgm2));
  EXPECT_FLOAT_EQ(m.torque_per_amp_Nm, static_cast<float>(d.torque_constant_Nm_A * n * d.gear_efficiency));
  EXPECT_FLOAT_EQ(m.volts_per_rad_s, static_cast<float>(d.torque_constant_Nm_A * n));
  EXPECT_FLOAT_EQ(m.coulomb_friction_Nm, static_cast<float>(d.friction_Nm * n));
  EXPECT_FLOAT_EQ(m.max_torque_Nm(), m.torque_per_amp_Nm * d.current_limit_A);
  // The data sheet's figures survive: 2342 S 024 CR on 43:1, 1 A on azimuth, 2 A on altitude.
  EXPECT_EQ(d.gear_ratio, 43);
  EXPECT_EQ(d.encoder_counts_per_rev, 2048);
  EXPECT_FLOAT_EQ(model_of(altitude_drive()).current_limit_A, 2.0f);
}

TEST(DriveModel, TheTuningRulePlacesThePolesAtTheAskedBandwidth) {
  auto rng = test::make_rng(302);
  for (int i = 0; i < 1000; ++i) {
    GearmotorData d = azimuth_drive();
    d.load_inertia_kgm2 = static_cast<float>(test::uniform(rng, 1e-5, 1e-2));
    const AxisModel m = model_of(d);
    const float w = static_cast<float>(test::uniform(rng, 100, 2000));
    const AxisGains g = tune_for(m, w);
    EXPECT_NEAR(g.velocity_kp_Nms / m.inertia_kgm2, w, 1e-3f * w);
    EXPECT_NEAR(g.position_kp_per_s, w / 4, 1e-3f * w);
    EXPECT_NEAR(g.velocity_ki_Nm_per_rad / g.velocity_kp_Nms, w / 8, 1e-3f * w);
    EXPECT_NEAR(g.integrator_limit_Nm, 0.3f * m.max_torque_Nm(), 1e-6f);
  }
}

// The bound as first written: both speed envelopes stored along the path, the lower one
// taken piece by piece. The shipped version stores nothing; it must agree.
double reference_bound_s(const AxisModel& m, double distance, int steps) {
  const double dx = std::fabs(distance) / steps;
  std::vector<double> forward(steps + 1, 0.0);
  double v = 0;
  for (int i = 0; i < steps; ++i) {
    const double current = std::clamp((m.supply_V - m.volts_per_rad_s * v) / m.resistance_ohm, 0.0,
                                      static_cast<double>(m.current_limit_A));
    const double a = (m.torque_per_amp_Nm * current - m.coulomb_friction_Nm - m.viscous_friction_Nms * v) /
                     m.inertia_kgm2;
    v = std::sqrt(std::max(0.0, v * v + 2 * a * dx));
    forward[i + 1] = v;
  }
  double backward = 0, t = 0;
  for (int i = steps; i > 0; --i) {
    const double a = (m.torque_per_amp_Nm * m.current_limit_A + m.coulomb_friction_Nm +
                      m.viscous_friction_Nms * backward) /
                     m.inertia_kgm2;
    const double next = std::sqrt(backward * backward + 2 * a * dx);
    t += 2 * dx / std::max(1e-9, std::min(forward[i], backward) + std::min(forward[i - 1], next));
    backward = next;
  }
  return t;
}

TEST(TimeOptimal, TheBoundAgreesWithTheStoredEnvelopeVersionOverRandomDrivesAndMoves) {
  auto rng = test::make_rng(303);
  for (int i = 0; i < 300; ++i) {
    GearmotorData d = i % 2 ? azimuth_drive() : altitude_drive();
    d.load_inertia_kgm2 *= static_cast<float>(test::uniform(rng, 0.2, 5));
    d.current_limit_A *= static_cast<float>(test::uniform(rng, 0.3, 1.5));
    const AxisModel m = model_of(d);
    const double distance = test::uniform(rng, 0.2, 90) * kPi / 180;
    const double bound = time_optimal_bound_s(m, static_cast<float>(distance), 1000);
    EXPECT_NEAR(bound, reference_bound_s(m, distance, 1000), 2e-3 * bound) << i;
  }
}

TEST(TimeOptimal, SaccadesWithTheirTorqueMarginAreNeverFasterThanTheDriveAllows) {
  auto rng = test::make_rng(304);
  for (int i = 0; i < 300; ++i) {
    const AxisModel m = model_of(i % 2 ? azimuth_drive() : altitude_drive());
    const float distance = static_cast<float>(test::uniform(rng, 0.5, 80) * kPi / 180);
    EXPECT_GE(time_optimal_duration_s(distance, saccade_limits(m, kShippedSaccadeMargin)),
              time_optimal_bound_s(m, distance))
        << distance;
  }
}

TEST(TimeOptimal, NothingToMoveOrNoDriveTakesNoTimeRatherThanNan) {
  const AxisModel m = model_of(azimuth_drive());
  EXPECT_EQ(time_optimal_bound_s(m, 0.0f), 0.0f);
  EXPECT_EQ(time_optimal_bound_s(AxisModel{}, 0.1f), 0.0f);
  EXPECT_EQ(time_optimal_bound_s(m, std::nanf("")), 0.0f);
  EXPECT_EQ(time_optimal_bound_s(m, 0.1f), time_optimal_bound_s(m, -0.1f));
}

}  // namespace
}  // namespace headkit::drive
