// SPDX-License-Identifier: MIT
// The wire's units in degrees: binary-angle steps (2^32 per turn) for angles, steps per
// millisecond for speeds, steps per millisecond squared for accelerations. One place, so
// the host, the tools and the tests cannot disagree about a factor of 1000.
#pragma once

#include <cstdint>

#include "headkit/protocol/messages.hpp"

namespace headkit::protocol {

inline constexpr double kStepsPerDegree = 4294967296.0 / 360.0;

// Nearest int32, saturating (the wire's angles wrap, but a value past the range is an
// error the caller checks before it gets here; saturating keeps it from becoming UB).
constexpr int32_t saturate_round(double x) {
  if (!(x == x)) return 0;  // NaN
  if (x >= 2147483647.0) return INT32_MAX;
  if (x <= -2147483648.0) return INT32_MIN;
  return static_cast<int32_t>(x < 0 ? x - 0.5 : x + 0.5);
}

constexpr int32_t steps_of_deg(double deg) { return saturate_round(deg * kStepsPerDegree); }
constexpr double deg_of_steps(int32_t steps) { return static_cast<double>(steps) / kStepsPerDegree; }
constexpr int32_t steps_per_ms_of_dps(double dps) { return saturate_round(dps * kStepsPerDegree / 1e3); }
constexpr int32_t steps_per_ms2_of_dps2(double dps2) { return saturate_round(dps2 * kStepsPerDegree / 1e6); }

// Telemetry's compact fields (their units are Telemetry's constants).
constexpr double deg_of_following_error(int16_t e) {
  return e * static_cast<double>(Telemetry::kFollowingErrorStepsPerUnit) / kStepsPerDegree;
}
constexpr double dps_of_telemetry_velocity(int16_t v) {
  return v * static_cast<double>(Telemetry::kVelocityStepsPerSecondPerUnit) / kStepsPerDegree;
}

// Gains travel as Q16 fixed point (SetGains).
constexpr int32_t q16_of(double x) { return saturate_round(x * kQ16One); }
constexpr double of_q16(int32_t q) { return q / static_cast<double>(kQ16One); }

}  // namespace headkit::protocol
