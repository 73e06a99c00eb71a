// SPDX-License-Identifier: MIT
// The gains a host may set on an axis, bounded by the axis's own model so that no value
// the wire can carry makes the cascade unstable at the loop rate. With the velocity
// loop's bandwidth w_v = velocity_kp / inertia:
//   w_v in [w_max / 10, w_max], w_max = min(0.6 x the encoder observer's bandwidth,
//     2 pi x loop rate / 30): the observer's and the sample delay's phase lag stay under
//     about 40 deg at the crossover (at 10 kHz and 3000 rad/s: 1800 rad/s);
//   position_kp in [w_v / 20, w_v / 2]: the position loop inside the velocity loop's
//     bandwidth (the shipped tuning: w_v / 4), and stiff enough to hold against friction
//     within about a degree without an integrator;
//   velocity_ki / velocity_kp (the integrator's corner) in [0, w_v / 4] (shipped: w_v / 8);
//   acceleration_ff in [0, 2]; integrator_limit_Nm in [0, the axis's peak torque].
// tests/servo/test_gain_bounds.cpp steps the simulated head with random gains at and
// inside these bounds (none may oscillate, stall or pass a limit) and checks that every
// value outside them is refused.
#pragma once

#include <stdint.h>

#include "headkit/firmware/axis_model.hpp"

namespace headkit::firmware {

// The bounds' ratios (the rule above).
// w_v down to w_max / 10: a decade of velocity bandwidth for a host to tune in, above the
// point where the loop stops holding against friction.
inline constexpr float kVelocityBandwidthSpan = 10.0f;
// position_kp down to w_v / 20: still stiff enough to hold within about a degree without
// an integrator.
inline constexpr float kPositionKpMinDivisor = 20.0f;
// The integrator's corner (velocity_ki / velocity_kp) up to w_v / 4: kept a factor of 4
// under the velocity loop's crossover, so its phase lag there stays small.
inline constexpr float kIntegratorCornerMaxDivisor = 4.0f;

struct GainBounds {
  float min_velocity_bandwidth_rad_s, max_velocity_bandwidth_rad_s;
};

constexpr GainBounds gain_bounds(float observer_bandwidth_rad_s, uint32_t loop_rate_hz) {
  const float by_observer = 0.6f * observer_bandwidth_rad_s;
  const float by_rate = 2.0f * kPi_f * static_cast<float>(loop_rate_hz) / 30.0f;
  const float w_max = by_observer < by_rate ? by_observer : by_rate;
  return {w_max / kVelocityBandwidthSpan, w_max};
}

// Which gain is out of bounds (the Nak's detail names it), or none.
enum class GainField : uint8_t {
  none = 0,
  position_kp = 1,
  velocity_kp = 2,
  velocity_ki = 3,
  acceleration_ff = 4,
  integrator_limit = 5,
};

constexpr GainField check_gains(const AxisGains& g, const AxisModel& m, const GainBounds& b) {
  // Written so that NaN fails every test.
  const float w_v = g.velocity_kp_Nms / m.inertia_kgm2;
  if (!(w_v >= b.min_velocity_bandwidth_rad_s && w_v <= b.max_velocity_bandwidth_rad_s)) return GainField::velocity_kp;
  if (!(g.position_kp_per_s >= w_v / kPositionKpMinDivisor && g.position_kp_per_s <= w_v / 2.0f))
    return GainField::position_kp;
  if (!(g.velocity_ki_Nm_per_rad >= 0.0f &&
        g.velocity_ki_Nm_per_rad <= g.velocity_kp_Nms * w_v / kIntegratorCornerMaxDivisor)) {
    return GainField::velocity_ki;
  }
  if (!(g.acceleration_ff >= 0.0f && g.acceleration_ff <= 2.0f)) return GainField::acceleration_ff;
  if (!(g.integrator_limit_Nm >= 0.0f && g.integrator_limit_Nm <= m.max_torque_Nm()))
    return GainField::integrator_limit;
  return GainField::none;
}

}  // namespace headkit::firmware
