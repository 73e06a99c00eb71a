// SPDX-License-Identifier: MIT
#include "headkit/firmware/pursuit_governor.hpp"

#include <math.h>

namespace headkit::firmware {
namespace {

float clamp(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }
float min_f(float a, float b) { return a < b ? a : b; }
float max_f(float a, float b) { return a > b ? a : b; }

}  // namespace

Reference govern_pursuit(const Reference& now, const Reference& target, const PursuitBounds& b, float dt_s) {
  const float envelope = kPursuitEnvelopeShare * b.max_acceleration_rad_s2;
  // Where the reference may be: the soft limits, or where it already is beyond them.
  const float lo = min_f(b.min_rad, now.position_rad), hi = max_f(b.max_rad, now.position_rad);

  const float target_p = clamp(target.position_rad, b.min_rad, b.max_rad);
  float target_v = clamp(target.velocity_rad_s, -b.max_velocity_rad_s, b.max_velocity_rad_s);
  if ((target_p >= b.max_rad && target_v > 0) || (target_p <= b.min_rad && target_v < 0)) target_v = 0;

  // Close the gap, no faster than one could still stop on it.
  const float gap = target_p - now.position_rad;
  const float gap_abs = gap < 0 ? -gap : gap;
  const float approach = min_f(gap_abs / kPursuitApproachTime_s, sqrtf(2.0f * envelope * gap_abs));
  float goal = target_v + (gap < 0 ? -approach : approach);

  // The braking envelope: toward a limit no faster than a stop at it allows.
  const float up = b.max_rad > now.position_rad ? sqrtf(2.0f * envelope * (b.max_rad - now.position_rad)) : 0.0f;
  const float down = now.position_rad > b.min_rad ? -sqrtf(2.0f * envelope * (now.position_rad - b.min_rad)) : 0.0f;
  const float goal_unbounded = goal;
  goal = clamp(goal, max_f(down, -b.max_velocity_rad_s), min_f(up, b.max_velocity_rad_s));

  // Speed up at the motion limit; slow down at up to the stop deceleration.
  const float change = goal - now.velocity_rad_s;
  const bool slowing = change * now.velocity_rad_s < 0;
  const float step = (slowing ? b.stop_deceleration_rad_s2 : b.max_acceleration_rad_s2) * dt_s;
  const float bounded_change = clamp(change, -step, step);
  const bool constrained = bounded_change != change || goal != goal_unbounded || target_p != target.position_rad ||
                           target_v != target.velocity_rad_s;

  float v = now.velocity_rad_s + bounded_change;
  float p = now.position_rad + 0.5f * (now.velocity_rad_s + v) * dt_s;
  if (p > hi) p = hi, v = min_f(v, 0.0f);
  if (p < lo) p = lo, v = max_f(v, 0.0f);
  const float a = constrained ? bounded_change / dt_s : target.acceleration_rad_s2;
  return {p, v, a};
}

}  // namespace headkit::firmware
