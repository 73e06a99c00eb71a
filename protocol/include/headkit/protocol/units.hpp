// The wire's units in degrees: binary-angle steps (2^32 per turn) for angles, steps per
// millisecond for speeds, steps per millisecond squared for accelerations. One place, so
// the host, the tools and the tests cannot disagree about a factor of 1000.
#pragma once

#include <cstdint>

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

// Telemetry's compact fields: following error in 2^-20 turn, velocity in 2^-12 turn/s.
constexpr double deg_of_following_error(int16_t e) { return e * 360.0 / 1048576.0; }
constexpr double dps_of_telemetry_velocity(int16_t v) { return v * 360.0 / 4096.0; }

// Gains travel as Q16 fixed point.
constexpr int32_t q16_of(double x) { return saturate_round(x * 65536.0); }
constexpr double of_q16(int32_t q) { return q / 65536.0; }

}  // namespace headkit::protocol
