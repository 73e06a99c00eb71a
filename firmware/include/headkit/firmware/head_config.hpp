// Everything a board tells the control core: the three axes (alt, az_left, az_right), the
// loop rate, the command watchdog, and the head's geometry and camera for pixel fixation.
#pragma once

#include <stdint.h>

#include "headkit/firmware/axis_model.hpp"
#include "headkit/protocol/messages.hpp"
#include "headkit/shared/gearmotor.hpp"
#include "headkit/shared/head_fixed.hpp"

namespace headkit::firmware {

inline constexpr int kAxisCount = protocol::kAxes;  // the wire's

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
  float oscillation_error_rad = 0.15f * kPi_f / 180.0f;
  uint32_t oscillation_half_cycles = 8;  // ... this many times ...
  uint32_t oscillation_window_ms = 200;  // ... within this: oscillation fault
  // A runaway: the measured speed beyond this share of the board's saccade speed.
  float overspeed_ratio = 1.3f;
};

// An axis driven by `d`, tuned by the shipped rule, within [min_deg, max_deg].
constexpr AxisConfig axis_config(const char* name, const drive::GearmotorData& d, float min_deg, float max_deg) {
  AxisConfig a{};
  a.name = name;
  a.model = drive::model_of(d);
  a.gains = drive::tune_for(a.model, drive::kShippedVelocityBandwidth_rad_s);
  a.motion = drive::saccade_limits(a.model, drive::kShippedSaccadeMargin);
  a.soft.min_rad = min_deg * kPi_f / 180.0f;
  a.soft.max_rad = max_deg * kPi_f / 180.0f;
  a.encoder.counts_per_motor_rev = d.encoder_counts_per_rev;
  a.encoder.gear_num = d.gear_ratio;
  a.encoder.gear_den = 1;
  a.encoder.direction = 1;
  a.encoder.zero_offset_counts = 0;
  a.observer_bandwidth_rad_s = 3000.0f;
  return a;
}

// The head this project ships for: the report's geometry and camera, two azimuth drives
// and one altitude drive, 10 kHz.
constexpr HeadConfig default_head_config(const char* board_name) {
  HeadConfig h{};
  h.board_name = board_name;
  h.axes[0] = axis_config("alt", drive::altitude_drive(), -45.0f, 45.0f);
  h.axes[1] = axis_config("az_left", drive::azimuth_drive(), -40.0f, 40.0f);
  h.axes[2] = axis_config("az_right", drive::azimuth_drive(), -40.0f, 40.0f);
  h.loop_rate_hz = 10000;
  h.watchdog_ms = 250;
  h.pursuit_timeout_ms = 100;
  h.pursuit_capture_rad = 1.0f * kPi_f / 180.0f;
  h.stall_error_rad = 3.0f * kPi_f / 180.0f;
  h.stall_ms = 100;
  h.encoder_stuck_ms = 5;
  h.limit_margin_rad = 1.0f * kPi_f / 180.0f;
  h.geometry = fx::HeadGeometry::report();
  h.camera = fx::Camera::report();
  return h;
}

}  // namespace headkit::firmware
