// SPDX-License-Identifier: MIT
// The saccade generator: reaches the target at rest, never exceeds its limits, takes the
// time-optimal duration from rest, and handles any initial velocity.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "headkit/firmware/trajectory.hpp"
#include "headkit/shared/time_optimal.hpp"

namespace headkit::firmware {
namespace {

TEST(Trajectory, RestToRestIsTimeOptimalAndWithinLimits) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<float> pos(-1.5f, 1.5f), vmax(0.5f, 10.0f), amax(5.0f, 500.0f);
  for (int i = 0; i < 5000; ++i) {
    const MotionLimits l{vmax(rng), amax(rng)};
    const float p0 = pos(rng), p1 = pos(rng);
    TrapezoidalTrajectory t;
    ASSERT_TRUE(t.plan(p0, 0, p1, l));
    const float expected = drive::time_optimal_duration_s(p1 - p0, l);
    ASSERT_NEAR(t.duration(), expected, 1e-4f * (1 + expected)) << i;
    const int steps = 400;
    for (int k = 0; k <= steps; ++k) {
      const TrajectoryPoint pt = t.at(t.duration() * static_cast<float>(k) / steps);
      ASSERT_LE(std::abs(pt.velocity), l.max_velocity * (1 + 1e-4f) + 1e-5f);
      ASSERT_LE(std::abs(pt.acceleration), l.max_acceleration * (1 + 1e-5f));
      ASSERT_GE(pt.position, std::min(p0, p1) - 1e-4f);
      ASSERT_LE(pt.position, std::max(p0, p1) + 1e-4f);
    }
    const TrajectoryPoint end = t.at(t.duration() + 1);
    ASSERT_EQ(end.position, p1);
    ASSERT_EQ(end.velocity, 0);
    // Continuous: the last planned instant meets the target.
    const TrajectoryPoint last = t.at(t.duration() * (1 - 1e-6f));
    ASSERT_NEAR(last.position, p1, 1e-4f) << i;
  }
}

TEST(Trajectory, AnyInitialVelocityEndsAtRestOnTheTarget) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<float> pos(-1, 1), vel(-12, 12);
  const MotionLimits l{7.0f, 200.0f};
  for (int i = 0; i < 5000; ++i) {
    const float p0 = pos(rng), v0 = vel(rng), p1 = pos(rng);
    TrapezoidalTrajectory t;
    ASSERT_TRUE(t.plan(p0, v0, p1, l));
    // Integrate the planned acceleration: position and velocity must follow the plan.
    float p = p0, v = v0;
    const float dt = 1e-5f;
    float lo = p0, hi = p0;
    for (float time = 0; time < t.duration(); time += dt) {
      const TrajectoryPoint pt = t.at(time + dt / 2);
      v += pt.acceleration * dt;
      p += v * dt;  // semi-implicit
      lo = std::min(lo, p);
      hi = std::max(hi, p);
      ASSERT_LE(std::abs(pt.acceleration), l.max_acceleration * 1.0001f);
    }
    ASSERT_NEAR(p, p1, 2e-3f) << i << " p0 " << p0 << " v0 " << v0 << " p1 " << p1;
    ASSERT_NEAR(v, 0, 3e-2f) << i;
    // The reported extremes bound where the motion goes (for the joint-limit check).
    ASSERT_LE(t.min_position(), lo + 2e-3f);
    ASSERT_GE(t.max_position(), hi - 2e-3f);
  }
}

TEST(Trajectory, TenAndTwentyDegreeSaccadesAtHeadLimits) {
  // 600 deg/s and 40000 deg/s^2: the human main sequence's 10 deg in ~45 ms is within reach.
  const float deg = kPi_f / 180;
  const MotionLimits l{600 * deg, 40000 * deg};
  EXPECT_NEAR(drive::time_optimal_duration_s(10 * deg, l) * 1000, 31.6f, 0.1f);
  EXPECT_NEAR(drive::time_optimal_duration_s(20 * deg, l) * 1000, 48.3f, 0.1f);
}

TEST(Trajectory, BadInputPlansNothing) {
  TrapezoidalTrajectory t;
  EXPECT_FALSE(t.plan(0, 0, NAN, {1, 1}));
  EXPECT_FALSE(t.plan(0, INFINITY, 1, {1, 1}));
  EXPECT_FALSE(t.plan(0, 0, 1, {0, 1}));
  EXPECT_FALSE(t.plan(0, 0, 1, {1, -1}));
}

}  // namespace
}  // namespace headkit::firmware
