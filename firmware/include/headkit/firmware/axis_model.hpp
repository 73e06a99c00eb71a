// One axis as the controller knows it: the gearmotor and load referred to the joint
// (output) side, the gains of its cascaded loop, its motion and soft limits, and its
// encoder. SI units throughout (rad, s, N m, V, A); float, for the Cortex-M4F's FPU.
#pragma once

#include "headkit/firmware/trajectory.hpp"
#include "headkit/shared/encoder.hpp"

namespace headkit::firmware {

struct AxisModel {
  float inertia_kgm2;          // motor rotor through the gearbox plus the load, at the joint
  float torque_per_amp_Nm;     // kt * gear ratio * gearbox efficiency, at the joint
  float volts_per_rad_s;       // back-EMF constant * gear ratio, at the joint
  float resistance_ohm;        // winding terminal resistance
  float supply_V;              // H-bridge supply
  float current_limit_A;       // the bridge's current limit (the firmware never asks more)
  float coulomb_friction_Nm;   // at the joint
  float viscous_friction_Nms;  // at the joint

  constexpr float max_torque_Nm() const { return torque_per_amp_Nm * current_limit_A; }
};

// The cascade: position P (1/s) -> velocity PI (N m per rad/s; N m per rad of integrated
// velocity error) -> torque, plus model feed-forward (inertia * acceleration, friction,
// back-EMF), then torque -> bridge voltage within the current limit.
struct AxisGains {
  float position_kp_per_s;
  float velocity_kp_Nms;
  float velocity_ki_Nm_per_rad;
  float acceleration_ff;       // 1.0: the model's inertia; 0 turns the feed-forward off
  float integrator_limit_Nm;
};

// Gains by pole placement for a velocity-loop bandwidth (rad/s): the position loop a
// quarter of it, the integrator corner an eighth (ODrive's rule of thumb, which keeps the
// cascade well damped).
constexpr AxisGains tune_for(const AxisModel& m, float velocity_bandwidth_rad_s) {
  const float kv = m.inertia_kgm2 * velocity_bandwidth_rad_s;
  return {velocity_bandwidth_rad_s / 4.0f, kv, kv * velocity_bandwidth_rad_s / 8.0f, 1.0f, 0.3f * m.max_torque_Nm()};
}

// Saccade limits that leave the loop `margin` (e.g. 0.1) of the plant's torque: the
// acceleration from the current limit after friction; the velocity at which the back-EMF
// still leaves the voltage to drive that accelerating current, less 3 % of the supply (the
// feedback's share at the corner of the trapezoid).
constexpr MotionLimits saccade_limits(const AxisModel& m, float margin) {
  const float torque = (1.0f - margin) * m.max_torque_Nm() - m.coulomb_friction_Nm;
  const float accel = torque / m.inertia_kgm2;
  const float headroom_V = 0.97f * m.supply_V - (1.0f - margin) * m.current_limit_A * m.resistance_ohm;
  return {headroom_V / m.volts_per_rad_s, accel};
}

struct SoftLimits {
  float min_rad, max_rad;
  constexpr bool contains(float p) const { return p >= min_rad && p <= max_rad; }
};

struct AxisConfig {
  const char* name;
  AxisModel model;
  AxisGains gains;
  MotionLimits motion;   // saccades
  SoftLimits soft;
  fx::EncoderConfig encoder;
  float observer_bandwidth_rad_s;  // the encoder's position/velocity tracking loop
};

}  // namespace headkit::firmware
