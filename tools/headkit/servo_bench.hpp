// SPDX-License-Identifier: MIT
// The servo benchmark over the protocol, as the issue defines it: saccades of 10 and 20
// deg on each axis (settle to 0.05 deg, overshoot, against the plant's time-optimal
// bound), pursuit of a 30 deg/s sinusoid (RMS error), and the control tick's cost from
// the firmware's own stats. Measured from telemetry, so the same code measures the
// simulator, the QEMU image or a real head.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "headkit/device/head_client.hpp"

namespace headkit::cli {

struct SaccadeFigure {
  std::string axis;
  double amplitude_deg, settle_ms, overshoot_deg, time_optimal_ms;
};
struct PursuitFigure {
  std::string axis;
  double peak_speed_dps, frequency_hz, rms_error_deg, max_error_deg;
};
struct TickFigure {
  double mean_ns, max_ns;
  bool instructions;                // measured under QEMU -icount shift=0: ns are Cortex-M4 instructions
  double share_of_168mhz_at_10khz;  // mean instructions / 16,800
  std::string measured_on;
};

// One axis following a streamed sinusoid (the others held at 0), with its telemetry.
struct SineRun {
  int axis;
  double peak_dps, frequency_hz, seconds, start_host_us;
  std::vector<device::TelemetrySample> samples;
  double target_deg(double host_us) const;
  double target_dps(double host_us) const;
  PursuitFigure figure() const;  // RMS and worst error after the first 0.5 s
};
SineRun pursue_sine(device::HeadClient& head, int axis, double peak_dps, double frequency_hz, double seconds);

// Every axis to 0, settled.
void home(device::HeadClient& head);

std::vector<SaccadeFigure> bench_saccades(device::HeadClient& head);
std::vector<PursuitFigure> bench_pursuit(device::HeadClient& head, double peak_dps = 30.0, double frequency_hz = 0.5,
                                         double seconds = 3.0);
TickFigure bench_tick(device::HeadClient& head, bool qemu);

}  // namespace headkit::cli
