// SPDX-License-Identifier: MIT
#include "headkit/firmware/trajectory.hpp"

#include <math.h>

namespace headkit::firmware {
namespace {
bool finite(float v) { return v == v && v - v == 0.0f; }
float sign_of(float v) { return v < 0 ? -1.0f : 1.0f; }
float max0(float v) { return v > 0 ? v : 0.0f; }
}  // namespace

bool TrapezoidalTrajectory::plan(float position, float velocity, float target, const MotionLimits& limits) {
  if (!finite(position) || !finite(velocity) || !finite(target) || !(limits.max_velocity > 0) ||
      !(limits.max_acceleration > 0) || !finite(limits.max_velocity) || !finite(limits.max_acceleration)) {
    return false;
  }
  const float a = limits.max_acceleration, vmax = limits.max_velocity;
  start_position_ = position;
  start_velocity_ = velocity;
  target_ = target;
  const float distance = target - position;
  // Which way to go: toward the target, unless stopping from the current velocity already
  // carries us past it, in which case the motion ends coming back.
  const float stop_distance = velocity * fabsf(velocity) / (2 * a);
  const float s = sign_of(distance - stop_distance);
  float cruise = s * vmax;
  accel_ = s * a;
  decel_ = -s * a;
  // Faster than the limit in the travel direction: slow down to it first.
  if (s * velocity > vmax) accel_ = -s * a;
  accel_time_ = (cruise - velocity) / accel_;
  decel_time_ = -cruise / decel_;
  const float min_distance = accel_time_ * (cruise + velocity) / 2 + decel_time_ * cruise / 2;
  if (s * distance < s * min_distance) {
    // Too short to reach the cruise speed: the peak where acceleration meets deceleration,
    // from v_peak^2 - v0^2 = 2 a d1 and v_peak^2 = 2 a d2 with d1 + d2 = distance.
    const float peak2 = max0(s * a * distance + velocity * velocity / 2);
    cruise = s * sqrtf(peak2);
    accel_ = s * a;
    accel_time_ = max0((cruise - velocity) / accel_);
    decel_time_ = max0(-cruise / decel_);
    cruise_time_ = 0;
  } else {
    cruise_time_ = (distance - min_distance) / cruise;
  }
  cruise_velocity_ = cruise;
  // The extremes: the start, the target, and where an initial velocity away from the
  // target comes to rest before turning.
  min_position_ = max_position_ = position;
  auto include = [this](float p) {
    if (p < min_position_) min_position_ = p;
    if (p > max_position_) max_position_ = p;
  };
  include(target);
  if (velocity * accel_ < 0) include(position - velocity * velocity / (2 * accel_));
  return true;
}

bool TrapezoidalTrajectory::plan_stop(float position, float velocity, float deceleration) {
  if (!finite(position) || !finite(velocity) || !finite(deceleration) || !(deceleration > 0)) return false;
  start_position_ = position;
  start_velocity_ = velocity;
  cruise_velocity_ = velocity;
  accel_ = 0;
  decel_ = velocity < 0 ? deceleration : -deceleration;
  accel_time_ = cruise_time_ = 0;
  decel_time_ = fabsf(velocity) / deceleration;
  target_ = position + velocity * decel_time_ / 2;
  min_position_ = position < target_ ? position : target_;
  max_position_ = position < target_ ? target_ : position;
  return true;
}

TrajectoryPoint TrapezoidalTrajectory::at(float t) const {
  if (t <= 0) return {start_position_, start_velocity_, 0};
  if (t < accel_time_) {
    return {start_position_ + start_velocity_ * t + accel_ * t * t / 2, start_velocity_ + accel_ * t, accel_};
  }
  const float p1 = start_position_ + start_velocity_ * accel_time_ + accel_ * accel_time_ * accel_time_ / 2;
  const float t1 = t - accel_time_;
  if (t1 < cruise_time_) return {p1 + cruise_velocity_ * t1, cruise_velocity_, 0};
  const float p2 = p1 + cruise_velocity_ * cruise_time_;
  const float t2 = t1 - cruise_time_;
  if (t2 < decel_time_)
    return {p2 + cruise_velocity_ * t2 + decel_ * t2 * t2 / 2, cruise_velocity_ + decel_ * t2, decel_};
  return {target_, 0, 0};
}

}  // namespace headkit::firmware
