// The drive of each axis: a coreless DC micromotor with a planetary gearhead and a motor
// encoder, of the class used in active camera heads. The numbers are the FAULHABER
// 2342 S 024 CR data sheet (24 V winding) with a 26/1 gearhead and an IE2-512 encoder;
// boards/sim/README.md says where each comes from and which are assumptions
// (the loads, the current limits, the lost motion). The firmware's nominal model and the
// simulator's plant both start from these.
#pragma once

#include <stdint.h>

namespace headkit::firmware {

struct GearmotorData {
  float resistance_ohm;            // terminal resistance
  float inductance_H;              // rotor inductance
  float torque_constant_Nm_A;      // = back-EMF constant in V s/rad
  float rotor_inertia_kgm2;
  float friction_Nm;               // motor friction torque
  float viscous_Nms;               // motor speed-proportional friction
  int32_t gear_ratio;              // motor turns per joint turn
  float gear_efficiency;
  int32_t encoder_counts_per_rev;  // quadrature counts per motor turn
  float supply_V;
  float current_limit_A;           // the H-bridge's current limit, set for this axis
  float load_inertia_kgm2;         // what the axis carries, about its own axis
  float backlash_rad;              // lost motion at the joint
};

inline constexpr float kPi = 3.14159265358979f;

// 2342 S 024 CR: R 7.1 ohm, L 265 uH, kM 26.1 mNm/A (kE 2.73 mV/rpm), J 5.8 g cm^2,
// friction 1.0 mNm, 5.0e-5 mNm/rpm; 26/1 gearhead 43:1 (3 stages, 80 %); IE2-512: 512 lines.
inline constexpr GearmotorData kFaulhaber2342Base = {
    7.1f, 265e-6f, 0.0261f, 5.8e-7f, 1.0e-3f, 5.0e-8f * 60.0f / (2.0f * kPi), 43, 0.8f, 4 * 512, 24.0f, 1.0f, 0.0f,
    0.0f};

// An azimuth axis carries one camera and lens (0.12 kg, its centre 34.9 mm from the axis,
// the report's AZ_OFFSET): 1.8e-4 kg m^2. The bridge limits it to 1 A.
constexpr GearmotorData azimuth_drive() {
  GearmotorData d = kFaulhaber2342Base;
  d.load_inertia_kgm2 = 1.8e-4f;
  d.current_limit_A = 1.0f;
  d.backlash_rad = 0.02f * kPi / 180.0f;  // a preloaded (zero-backlash) gearhead's residual
  return d;
}

// The altitude axis carries both eyes (camera plus azimuth drive, 0.21 kg each, about
// 70 mm from the tilt axis) and their bracket: 2.4e-3 kg m^2, so its bridge allows 2 A
// (the motor's peak rating, for the tens of ms a saccade lasts).
constexpr GearmotorData altitude_drive() {
  GearmotorData d = kFaulhaber2342Base;
  d.load_inertia_kgm2 = 2.4e-3f;
  d.current_limit_A = 2.0f;
  d.backlash_rad = 0.02f * kPi / 180.0f;
  return d;
}

}  // namespace headkit::firmware
