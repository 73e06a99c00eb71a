// SPDX-License-Identifier: MIT
// A simulated axis: a DC gearmotor driving a load through a gearbox with lost motion, as
// the boards without real motors (the native simulator, the QEMU image) need it.
//   electrical: L di/dt = V - R i - kE w_motor, the bridge clamping |i| to its limit;
//   mechanical: the rotor (and gears) on the motor side, the load (camera) on the joint
//   side, coupled rigidly while the gear teeth touch and not at all inside the backlash
//   gap; Coulomb (with stiction) and viscous friction; a perfectly inelastic contact when
//   the gap closes;
//   sensor: a quadrature encoder on the motor shaft (floor of the angle in counts).
// Float, freestanding, no allocation: it runs inside the Cortex-M4 image too.
#pragma once

#include <stdint.h>

#include "headkit/shared/gearmotor.hpp"

namespace headkit::plant {

class GearmotorPlant {
 public:
  static constexpr float kDefaultSubstep_s = 25e-6f;  // a quarter of the 10 kHz control tick
  explicit GearmotorPlant(const drive::GearmotorData& data, float substep_s = kDefaultSubstep_s);

  // Advances by dt (a whole number of substeps is taken) with the bridge
  //   drive: at `duty` in [-1, 1] of the supply, the current clamped to the bridge's limit;
  //   off:   open (coasting: the current decays through the diodes, modelled as forced to
  //          zero);
  //   brake: the winding shorted (0 V across it, L di/dt = -R i - kE w): the back-EMF's own
  //          current brakes the motor; the bridge's current limit does not act (its
  //          chopper is off), so the current is what the winding and the speed make it.
  void step(float dt_s, drive::Bridge mode, float duty);

  int32_t encoder_counts() const;
  float load_angle_rad() const { return load_angle_; }  // what the camera sees
  float load_velocity_rad_s() const { return load_velocity_; }
  float motor_angle_at_joint_rad() const { return motor_angle_; }  // motor angle / gear ratio
  float current_A() const { return current_; }
  void set_angle(float joint_rad);  // both sides, at rest, teeth in the middle of the gap
  // Fault injection for tests: the encoder reads this count forever.
  void freeze_encoder() { encoder_frozen_ = true, frozen_counts_ = encoder_counts(); }
  // For tests: a knock that sets the whole axis turning at this speed.
  void knock(float joint_velocity_rad_s) { motor_velocity_ = load_velocity_ = joint_velocity_rad_s; }
  // Fault injection for tests: the encoder's A and B channels swapped (it counts backwards).
  void reverse_encoder() { encoder_reversed_ = !encoder_reversed_; }

  const drive::GearmotorData& data() const { return data_; }

 private:
  void substep(float h, drive::Bridge mode, float volts);

  drive::GearmotorData data_;
  float substep_s_;
  float current_decay_;  // exp(-h R / L) for one substep
  // Joint-referred motor side and load side.
  float motor_inertia_, motor_friction_, motor_viscous_, torque_per_amp_, emf_per_rad_s_;
  float motor_angle_ = 0, motor_velocity_ = 0;
  float load_angle_ = 0, load_velocity_ = 0;
  float current_ = 0;
  float time_debt_ = 0;
  bool encoder_frozen_ = false;
  bool encoder_reversed_ = false;
  int32_t frozen_counts_ = 0;
};

}  // namespace headkit::plant
