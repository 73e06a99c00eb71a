// SPDX-License-Identifier: MIT
// One axis's drive as the controller models it: the gearmotor and load referred to the
// joint (output) side, the gains of its cascaded loop by the project's tuning rule, and
// the saccade limits the drive allows. SI units throughout (rad, s, N m, V, A); float, for
// the Cortex-M4F's FPU. The firmware runs on these; the host reads the running values
// back from the head (protocol AxisModelReport) and uses the same functions on them, so a
// tool's figures follow the motor actually fitted. Freestanding, constexpr.
#pragma once

#include "headkit/shared/gearmotor.hpp"

namespace headkit::drive {

struct AxisModel {
  float inertia_kgm2 = 0;          // motor rotor through the gearbox plus the load, at the joint
  float torque_per_amp_Nm = 0;     // kt * gear ratio * gearbox efficiency, at the joint
  float volts_per_rad_s = 0;       // back-EMF constant * gear ratio, at the joint
  float resistance_ohm = 0;        // winding terminal resistance
  float supply_V = 0;              // H-bridge supply
  float current_limit_A = 0;       // the bridge's current limit (the firmware never asks more)
  float coulomb_friction_Nm = 0;   // at the joint
  float viscous_friction_Nms = 0;  // at the joint

  constexpr float max_torque_Nm() const { return torque_per_amp_Nm * current_limit_A; }
};

// The cascade: position P (1/s) -> velocity PI (N m per rad/s; N m per rad of integrated
// velocity error) -> torque, plus model feed-forward (inertia * acceleration, friction,
// back-EMF), then torque -> bridge voltage within the current limit.
struct AxisGains {
  float position_kp_per_s = 0;
  float velocity_kp_Nms = 0;
  float velocity_ki_Nm_per_rad = 0;
  float acceleration_ff = 0;  // 1.0: the model's inertia; 0 turns the feed-forward off
  float integrator_limit_Nm = 0;
};

// A saccade's bounds (the trapezoid's cruise speed and its acceleration).
struct MotionLimits {
  float max_velocity = 0;      // rad/s, > 0
  float max_acceleration = 0;  // rad/s^2, > 0
};

// The nominal model of a drive, at the joint.
constexpr AxisModel model_of(const GearmotorData& d) {
  const float n = static_cast<float>(d.gear_ratio);
  AxisModel m;
  m.inertia_kgm2 = d.rotor_inertia_kgm2 * n * n + d.load_inertia_kgm2;
  m.torque_per_amp_Nm = d.torque_constant_Nm_A * n * d.gear_efficiency;
  m.volts_per_rad_s = d.torque_constant_Nm_A * n;
  m.resistance_ohm = d.resistance_ohm;
  m.supply_V = d.supply_V;
  m.current_limit_A = d.current_limit_A;
  m.coulomb_friction_Nm = d.friction_Nm * n;
  m.viscous_friction_Nms = d.viscous_Nms * n * n;
  return m;
}

// Gains by pole placement for a velocity-loop bandwidth (rad/s): the position loop a
// quarter of it, the integrator corner an eighth (ODrive's rule of thumb, which keeps the
// cascade well damped); the integrator may hold 30 % of the peak torque.
constexpr AxisGains tune_for(const AxisModel& m, float velocity_bandwidth_rad_s) {
  AxisGains g;
  g.position_kp_per_s = velocity_bandwidth_rad_s / 4.0f;
  g.velocity_kp_Nms = m.inertia_kgm2 * velocity_bandwidth_rad_s;
  g.velocity_ki_Nm_per_rad = g.velocity_kp_Nms * velocity_bandwidth_rad_s / 8.0f;
  g.acceleration_ff = 1.0f;
  g.integrator_limit_Nm = 0.3f * m.max_torque_Nm();
  return g;
}

// Saccade limits that leave the loop `margin` (e.g. 0.1) of the plant's torque: the
// acceleration from the current limit after friction; the velocity at which the back-EMF
// still leaves the voltage to drive that accelerating current, less 3 % of the supply (the
// feedback's share at the corner of the trapezoid).
constexpr MotionLimits saccade_limits(const AxisModel& m, float margin) {
  const float torque = (1.0f - margin) * m.max_torque_Nm() - m.coulomb_friction_Nm;
  const float headroom_V = 0.97f * m.supply_V - (1.0f - margin) * m.current_limit_A * m.resistance_ohm;
  MotionLimits l;
  l.max_velocity = headroom_V / m.volts_per_rad_s;
  l.max_acceleration = torque / m.inertia_kgm2;
  return l;
}

// The shipped tuning: the velocity loop at 1000 rad/s, saccades with 10 % torque margin.
inline constexpr float kShippedVelocityBandwidth_rad_s = 1000.0f;
inline constexpr float kShippedSaccadeMargin = 0.1f;

}  // namespace headkit::drive
