// SPDX-License-Identifier: MIT
// The drive of each axis: a coreless DC micromotor with a planetary gearhead and a motor
// encoder, of the class used in active camera heads. The numbers are the FAULHABER
// 2342 S 024 CR data sheet (24 V winding) with a 26/1 gearhead and an IE2-512 encoder;
// boards/sim/README.md says where each comes from and which are assumptions (the loads,
// the current limits, the lost motion). The firmware's nominal model (drive_model.hpp)
// and the simulator's plant (boards/plant) both start from these. Freestanding.
#pragma once

#include <stdint.h>

#include "headkit/shared/pi.hpp"

namespace headkit::drive {

// What an H-bridge does with its motor's winding.
enum class Bridge : uint8_t {
  off,    // every switch open: the winding floats and the axis coasts (moved by hand)
  drive,  // switching at the commanded duty
  brake,  // both low-side switches on: the winding shorted, so the back-EMF's own current
          // brakes the axis (no power from the supply; needs no sensor; the stop of an
          // axis whose loop cannot be trusted, and how a latched fault or e-stop rests)
};

struct GearmotorData {
  float resistance_ohm = 0;        // terminal resistance
  float inductance_H = 0;          // rotor inductance
  float torque_constant_Nm_A = 0;  // = back-EMF constant in V s/rad
  float rotor_inertia_kgm2 = 0;
  float friction_Nm = 0;   // motor friction torque
  float viscous_Nms = 0;   // motor speed-proportional friction
  int32_t gear_ratio = 1;  // motor turns per joint turn
  float gear_efficiency = 1;
  int32_t encoder_counts_per_rev = 0;  // quadrature counts per motor turn
  float supply_V = 0;
  float current_limit_A = 0;    // the H-bridge's current limit, set for this axis
  float load_inertia_kgm2 = 0;  // what the axis carries, about its own axis
  float backlash_rad = 0;       // lost motion at the joint
};

// 2342 S 024 CR: R 7.1 ohm, L 265 uH, kM 26.1 mNm/A (kE 2.73 mV/rpm), J 5.8 g cm^2,
// friction 1.0 mNm, 5.0e-5 mNm/rpm; 26/1 gearhead 43:1 (3 stages, 80 %); IE2-512: 512
// lines, so 2048 quadrature counts per motor turn; a 24 V supply.
constexpr GearmotorData faulhaber_2342() {
  GearmotorData d;
  d.resistance_ohm = 7.1f;
  d.inductance_H = 265e-6f;
  d.torque_constant_Nm_A = 0.0261f;
  d.rotor_inertia_kgm2 = 5.8e-7f;
  d.friction_Nm = 1.0e-3f;
  d.viscous_Nms = 5.0e-8f * 60.0f / (2.0f * kPi_f);  // 5.0e-5 mNm/rpm
  d.gear_ratio = 43;
  d.gear_efficiency = 0.8f;
  d.encoder_counts_per_rev = 4 * 512;
  d.supply_V = 24.0f;
  return d;
}

// An azimuth axis carries one camera and lens (0.12 kg, its centre 34.9 mm from the axis,
// the report's AZ_OFFSET): 1.8e-4 kg m^2. The bridge limits it to 1 A.
constexpr GearmotorData azimuth_drive() {
  GearmotorData d = faulhaber_2342();
  d.load_inertia_kgm2 = 1.8e-4f;
  d.current_limit_A = 1.0f;
  d.backlash_rad = 0.02f * kPi_f / 180.0f;  // a preloaded (zero-backlash) gearhead's residual
  return d;
}

// The altitude axis carries both eyes (camera plus azimuth drive, 0.21 kg each, about
// 70 mm from the tilt axis) and their bracket: 2.4e-3 kg m^2, so its bridge allows 2 A
// (the motor's peak rating, for the tens of ms a saccade lasts).
constexpr GearmotorData altitude_drive() {
  GearmotorData d = faulhaber_2342();
  d.load_inertia_kgm2 = 2.4e-3f;
  d.current_limit_A = 2.0f;
  d.backlash_rad = 0.02f * kPi_f / 180.0f;
  return d;
}

}  // namespace headkit::drive
