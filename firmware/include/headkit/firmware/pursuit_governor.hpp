// SPDX-License-Identifier: MIT
// The pursuit reference: each tick, the next (position, velocity, acceleration) the axis
// is asked to follow toward a streamed target, within the axis's limits whatever the
// target does. The target is clamped to the soft limits and its velocity to the axis's
// maximum; the reference closes any gap to it without overshoot (at most the gap over
// `approach_time_s`, and never faster than it could still stop on the target); it speeds
// up at no more than the motion limit's acceleration; and it never goes faster toward a
// soft limit than it could still stop at, decelerating at 0.8 x that acceleration, so it
// brakes ahead of a limit and arrives there at rest. Slowing down may use the stop
// deceleration (the board's, at least the motion limit's), so a reference that a
// narrower limit left outside its envelope is brought back under it.
// A reference that starts outside the soft limits (an axis enabled beyond them) only
// moves back toward them. Freestanding, float, no state: the caller keeps the reference.
#pragma once

#include "headkit/firmware/axis_controller.hpp"

namespace headkit::firmware {

struct PursuitBounds {
  float min_rad, max_rad;
  float max_velocity_rad_s, max_acceleration_rad_s2;
  float stop_deceleration_rad_s2;  // >= max_acceleration_rad_s2
};

inline constexpr float kPursuitEnvelopeShare = 0.8f;  // of max_acceleration, braking ahead of a limit
inline constexpr float kPursuitApproachTime_s = 1e-3f;

Reference govern_pursuit(const Reference& now, const Reference& target, const PursuitBounds& bounds, float dt_s);

// How far an axis at `velocity` travels while stopping at `deceleration`.
inline float stopping_distance(float velocity, float deceleration) {
  return velocity * (velocity < 0 ? -velocity : velocity) / (2.0f * deceleration);
}

}  // namespace headkit::firmware
