// SPDX-License-Identifier: MIT
// The wire's units: degrees round-trip through binary-angle steps to half a step, speeds
// and accelerations scale by the right power of 1000, and values past the range saturate
// instead of wrapping.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "headkit/protocol/units.hpp"

namespace headkit::protocol {
namespace {

TEST(ProtocolUnits, DegreesRoundTripThroughStepsToHalfAStep) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> deg(-179.999, 179.999);
  const double half_step_deg = 0.5 / kStepsPerDegree;
  for (int i = 0; i < 100000; ++i) {
    const double d = deg(rng);
    ASSERT_NEAR(deg_of_steps(steps_of_deg(d)), d, half_step_deg * 1.0001) << d;
  }
  EXPECT_EQ(steps_of_deg(90.0), 1 << 30);
  EXPECT_EQ(steps_of_deg(-90.0), -(1 << 30));
  EXPECT_DOUBLE_EQ(deg_of_steps(INT32_MIN), -180.0);
}

TEST(ProtocolUnits, SpeedsAndAccelerationsArePerMillisecond) {
  // 360 deg/s is 2^32 steps per 1000 ms; 360 deg/s^2 is 2^32 steps per 10^6 ms^2.
  EXPECT_EQ(steps_per_ms_of_dps(360.0), steps_of_deg(360.0 / 1000.0));
  EXPECT_NEAR(steps_per_ms_of_dps(360.0), 4294967.296, 0.5);
  EXPECT_NEAR(steps_per_ms2_of_dps2(360.0), 4294.967296, 0.5);
  EXPECT_EQ(steps_per_ms_of_dps(-100.0), -steps_per_ms_of_dps(100.0));  // rounds symmetrically
}

TEST(ProtocolUnits, OutOfRangeSaturatesAndNanIsZero) {
  EXPECT_EQ(steps_of_deg(1e9), INT32_MAX);
  EXPECT_EQ(steps_of_deg(-1e9), INT32_MIN);
  EXPECT_EQ(steps_of_deg(std::numeric_limits<double>::infinity()), INT32_MAX);
  EXPECT_EQ(steps_of_deg(std::numeric_limits<double>::quiet_NaN()), 0);
}

}  // namespace
}  // namespace headkit::protocol
