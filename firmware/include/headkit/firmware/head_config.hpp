// Everything a board tells the control core: the three axes (alt, az_left, az_right), the
// loop rate, the command watchdog, and the head's geometry and camera for pixel fixation.
#pragma once

#include <stdint.h>

#include "headkit/firmware/axis_model.hpp"
#include "headkit/firmware/gearmotor.hpp"
#include "headkit/shared/head_fixed.hpp"

namespace headkit::firmware {

inline constexpr int kAxisCount = 3;

struct HeadConfig {
  const char* board_name;
  AxisConfig axes[kAxisCount];
  uint32_t loop_rate_hz;
  uint32_t watchdog_ms;           // host silent this long while moving: controlled stop
  uint32_t pursuit_timeout_ms;    // no pursuit target this long: controlled stop
  float pursuit_capture_rad;      // a pursuit target farther than this is caught by a saccade first
  float stall_error_rad;          // following error beyond this ...
  uint32_t stall_ms;              // ... for this long: stall fault
  uint32_t encoder_stuck_ms;      // counts frozen while driven at half torque or more: encoder fault
                                  // (at half torque an axis moves a count in under a ms)
  float limit_margin_rad;         // measured position beyond a soft limit by this: fault
  fx::HeadGeometry geometry;
  fx::Camera camera;
  // An unstable loop (OscillationMonitor): the following error swinging across +-this ...
  float oscillation_error_rad = 0.15f * kPi / 180.0f;
  uint32_t oscillation_half_cycles = 8;  // ... this many times ...
  uint32_t oscillation_window_ms = 200;  // ... within this: oscillation fault
  // A runaway: the measured speed beyond this share of the board's saccade speed.
  float overspeed_ratio = 1.3f;
};

// The nominal model of a drive, at the joint.
constexpr AxisModel model_of(const GearmotorData& d) {
  const float n = static_cast<float>(d.gear_ratio);
  return {d.rotor_inertia_kgm2 * n * n + d.load_inertia_kgm2,
          d.torque_constant_Nm_A * n * d.gear_efficiency,
          d.torque_constant_Nm_A * n,
          d.resistance_ohm,
          d.supply_V,
          d.current_limit_A,
          d.friction_Nm * n,
          d.viscous_Nms * n * n};
}

constexpr AxisConfig axis_config(const char* name, const GearmotorData& d, float min_deg, float max_deg) {
  const AxisModel m = model_of(d);
  return {name,
          m,
          tune_for(m, 1000.0f),
          saccade_limits(m, 0.1f),
          {min_deg * kPi / 180.0f, max_deg * kPi / 180.0f},
          {d.encoder_counts_per_rev, d.gear_ratio, 1, 1, 0},
          3000.0f};
}

// The head this project ships for: the report's geometry and camera, two azimuth drives
// and one altitude drive, 10 kHz.
constexpr HeadConfig default_head_config(const char* board_name) {
  return {board_name,
          {axis_config("alt", altitude_drive(), -45.0f, 45.0f), axis_config("az_left", azimuth_drive(), -40.0f, 40.0f),
           axis_config("az_right", azimuth_drive(), -40.0f, 40.0f)},
          10000,
          250,
          100,
          1.0f * kPi / 180.0f,
          3.0f * kPi / 180.0f,
          100,
          5,
          1.0f * kPi / 180.0f,
          fx::HeadGeometry::report(),
          fx::Camera::report()};
}

}  // namespace headkit::firmware
