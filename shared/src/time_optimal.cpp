// SPDX-License-Identifier: MIT
#include "headkit/shared/time_optimal.hpp"

#include "headkit/shared/float_math.hpp"

namespace headkit::drive {
namespace {

using fx::abs_f;
using fx::sqrt_f;

float clamp_f(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }

// Speed after one more piece `dx` of the path from speed v: accelerating at full current
// while the supply can drive it against the back-EMF, less friction ...
float accelerated(const AxisModel& m, float v, float dx) {
  const float current = clamp_f((m.supply_V - m.volts_per_rad_s * v) / m.resistance_ohm, 0.0f, m.current_limit_A);
  const float a = (m.torque_per_amp_Nm * current - m.coulomb_friction_Nm - m.viscous_friction_Nms * v) / m.inertia_kgm2;
  return sqrt_f(v * v + 2.0f * a * dx);
}

// ... and one piece earlier on the way to a stop: full braking current, friction helping.
float braked(const AxisModel& m, float v, float dx) {
  const float a = (m.torque_per_amp_Nm * m.current_limit_A + m.coulomb_friction_Nm + m.viscous_friction_Nms * v) /
                  m.inertia_kgm2;
  return sqrt_f(v * v + 2.0f * a * dx);
}

// The envelopes `pieces` pieces from the start (accelerating) or from the end (braking).
float accelerating_speed(const AxisModel& m, float dx, int pieces) {
  float v = 0;
  for (int i = 0; i < pieces; ++i) v = accelerated(m, v, dx);
  return v;
}
float braking_speed(const AxisModel& m, float dx, int pieces) {
  float v = 0;
  for (int i = 0; i < pieces; ++i) v = braked(m, v, dx);
  return v;
}

}  // namespace

float time_optimal_duration_s(float distance_rad, const MotionLimits& limits) {
  const float d = abs_f(distance_rad), a = limits.max_acceleration, v = limits.max_velocity;
  return d < v * v / a ? 2 * sqrt_f(d / a) : d / v + v / a;
}

float time_optimal_bound_s(const AxisModel& m, float distance_rad, int steps) {
  if (steps < 2 || !(m.inertia_kgm2 > 0) || !(m.current_limit_A > 0)) return 0.0f;
  const float dx = abs_f(distance_rad) / static_cast<float>(steps);
  if (!(dx > 0)) return 0.0f;
  // The accelerating envelope rises along the path and the braking one falls, so they
  // cross once: find the piece where they do (bisection), then walk each side once.
  int lo = 0, hi = steps;  // accelerating < braking at lo, >= at hi
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (accelerating_speed(m, dx, mid) < braking_speed(m, dx, steps - mid)) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  // Each piece at the mean of its end speeds: accelerating up to the crossing piece,
  // braking after it, and the crossing piece from one envelope to the other.
  float t = 0, v = 0;
  for (int i = 0; i < lo; ++i) {
    const float next = accelerated(m, v, dx);
    t += 2.0f * dx / (v + next > 1e-9f ? v + next : 1e-9f);
    v = next;
  }
  float w = 0;  // braking, from the target back to the crossing piece's far end
  for (int i = steps; i > lo + 1; --i) {
    const float earlier = braked(m, w, dx);
    t += 2.0f * dx / (w + earlier);
    w = earlier;
  }
  t += 2.0f * dx / (v + w > 1e-9f ? v + w : 1e-9f);
  return t;
}

}  // namespace headkit::drive
