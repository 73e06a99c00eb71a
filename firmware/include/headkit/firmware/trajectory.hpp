// SPDX-License-Identifier: MIT
// Time-optimal point-to-point motion for one axis within velocity and acceleration limits
// (a trapezoid, or a triangle when the move is too short to reach full speed), from any
// current position and velocity to rest at a target: the saccade generator. Float (the
// Cortex-M4F has an FPU); freestanding, no allocation.
#pragma once

#include "headkit/shared/drive_model.hpp"

namespace headkit::firmware {

using drive::MotionLimits;

struct TrajectoryPoint {
  float position, velocity, acceleration;
};

class TrapezoidalTrajectory {
 public:
  // Plans from (position, velocity) to rest at target. Returns false (and plans nothing)
  // for non-finite input or limits that are not positive.
  bool plan(float position, float velocity, float target, const MotionLimits& limits);

  // A stop: from (position, velocity) straight to rest at `deceleration` (> 0), ending
  // wherever that takes it (never turned back toward a target). False for non-finite
  // input or a deceleration that is not positive.
  bool plan_stop(float position, float velocity, float deceleration);

  // The set point at time t (s) since the plan; before 0 the start, after the end the
  // target at rest.
  TrajectoryPoint at(float t) const;

  float duration() const { return accel_time_ + cruise_time_ + decel_time_; }
  // The farthest the plan goes from its start toward and past the target: to check it
  // against the joint limits before following it.
  float min_position() const { return min_position_; }
  float max_position() const { return max_position_; }
  float peak_velocity() const { return cruise_velocity_; }

 private:
  float start_position_ = 0, start_velocity_ = 0, target_ = 0;
  float accel_ = 0, decel_ = 0;  // signed
  float cruise_velocity_ = 0;
  float accel_time_ = 0, cruise_time_ = 0, decel_time_ = 0;
  float min_position_ = 0, max_position_ = 0;
};

}  // namespace headkit::firmware
