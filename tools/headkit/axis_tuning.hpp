// SPDX-License-Identifier: MIT
// `headkit tune`: a step and a sine on one axis, the figures a loop tuner reads (rise,
// settle, overshoot, steady-state and tracking error), the axis's mechanics identified
// from the same telemetry, and the gains the project's tuning rule (drive::tune_for)
// gives for the identified mechanics. Measured from telemetry, so it works the same on
// the simulator, the QEMU image and a real head.
#pragma once

#include <string>

#include "headkit/device/head_client.hpp"
#include "headkit/drive_model.hpp"
#include "servo_bench.hpp"
#include "svg_plot.hpp"

namespace headkit::cli {

struct TuneOptions {
  double step_deg = 10;
  double sine_peak_dps = 30, sine_hz = 1, sine_seconds = 3;
  double bandwidth_rad_s = 1000;  // the velocity loop's, for the suggested gains
};

struct StepFigures {
  double amplitude_deg, rise_ms, settle_ms, overshoot_deg, overshoot_percent, steady_state_error_deg,
      max_following_error_deg;
};

// tau = J alpha + b omega + c sign(omega), fitted by least squares to the torque the
// loop asked for (effort x the drive's rated torque) while the axis moved.
struct IdentifiedAxis {
  double inertia_kgm2, viscous_Nms, coulomb_Nm;
  double model_inertia_kgm2;  // the drive model the head reports, for comparison
  double fit_rms_percent;     // residual, in percent of the rated torque
  int samples;
};

struct TuneReport {
  int axis;
  std::string axis_name;
  StepFigures step;
  PursuitFigure sine;
  IdentifiedAxis identified;
  drive::AxisGains nominal_gains, suggested_gains;  // the head's running gains; the rule's for the fit
  double bandwidth_rad_s;
  // What the plot shows: the step's telemetry from the move's start, and the sine run.
  std::vector<device::TelemetrySample> step_samples;
  double step_start_host_us;
  SineRun sine_run;
};

TuneReport tune_axis(device::HeadClient& head, int axis, const TuneOptions& options = {});
SvgPlot tune_plot(const TuneReport& report);

}  // namespace headkit::cli
