// SPDX-License-Identifier: MIT
#include "axis_tuning.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "headkit/error.hpp"
#include "headkit/protocol/units.hpp"

namespace headkit::cli {
namespace {

constexpr double kRadPerDeg = kPi / 180;

double position_deg(const device::TelemetrySample& s, int axis) {
  return device::deg_of_steps(s.telemetry.position[axis]);
}
double velocity_dps(const device::TelemetrySample& s, int axis) {
  return protocol::dps_of_telemetry_velocity(s.telemetry.velocity[axis]);
}
bool in_motion(const device::TelemetrySample& s, int axis) {
  const auto state = static_cast<protocol::AxisState>(s.telemetry.state[axis]);
  return state == protocol::AxisState::moving || state == protocol::AxisState::tracking;
}

// The first time (ms after start) the position crosses `level` going from 0 toward amplitude.
double crossing_ms(const std::vector<device::TelemetrySample>& samples, int axis, double start_us, double level) {
  for (const auto& s : samples) {
    if (s.host_time_us >= start_us && position_deg(s, axis) >= level) return (s.host_time_us - start_us) / 1e3;
  }
  return NAN;
}

StepFigures step_figures(const std::vector<device::TelemetrySample>& samples, int axis, double start_us,
                         double amplitude_deg, double settle_ms) {
  StepFigures f{};
  f.amplitude_deg = amplitude_deg;
  f.settle_ms = settle_ms;
  f.rise_ms = crossing_ms(samples, axis, start_us, 0.9 * amplitude_deg) -
              crossing_ms(samples, axis, start_us, 0.1 * amplitude_deg);
  double overshoot = 0, tail_sum = 0;
  int tail_n = 0;
  const double end_us = samples.back().host_time_us;
  for (const auto& s : samples) {
    if (s.host_time_us < start_us) continue;
    overshoot = std::max(overshoot, position_deg(s, axis) - amplitude_deg);
    if (in_motion(s, axis)) {
      f.max_following_error_deg = std::max(
          f.max_following_error_deg, std::fabs(protocol::deg_of_following_error(s.telemetry.following_error[axis])));
    }
    if (s.host_time_us > end_us - 50e3) {  // the last 50 ms, held
      tail_sum += position_deg(s, axis) - amplitude_deg;
      ++tail_n;
    }
  }
  f.overshoot_deg = overshoot;
  f.overshoot_percent = 100 * overshoot / amplitude_deg;
  f.steady_state_error_deg = tail_n ? tail_sum / tail_n : NAN;
  return f;
}

// Rows of the friction/inertia regression from one recording: the acceleration by a
// central difference of the observer's velocity over +-2 frames.
void add_rows(const std::vector<device::TelemetrySample>& samples, int axis, double rated_torque_Nm,
              std::vector<Eigen::Vector3d>& rows, std::vector<double>& torques) {
  for (size_t k = 2; k + 2 < samples.size(); ++k) {
    const auto& a = samples[k - 2];
    const auto& b = samples[k + 2];
    if (!in_motion(a, axis) || !in_motion(samples[k], axis) || !in_motion(b, axis)) continue;
    const double dt_s = (b.host_time_us - a.host_time_us) * 1e-6;
    if (!(dt_s > 1e-3 && dt_s < 0.02)) continue;  // a lost frame in between
    const double effort = samples[k].telemetry.effort[axis] / 100.0;
    if (std::fabs(effort) >= 0.99) continue;  // saturated: the torque is not what was asked
    const double omega = velocity_dps(samples[k], axis) * kRadPerDeg;
    const double alpha = (velocity_dps(b, axis) - velocity_dps(a, axis)) * kRadPerDeg / dt_s;
    // A smooth sign: friction changes direction over +-0.5 deg/s, not in one frame.
    rows.emplace_back(alpha, omega, std::tanh(omega / (0.5 * kRadPerDeg)));
    torques.push_back(effort * rated_torque_Nm);
  }
}

IdentifiedAxis identify(const TuneReport& r, const drive::AxisModel& model) {
  std::vector<Eigen::Vector3d> rows;
  std::vector<double> torques;
  add_rows(r.step_samples, r.axis, model.max_torque_Nm(), rows, torques);
  add_rows(r.sine_run.samples, r.axis, model.max_torque_Nm(), rows, torques);
  if (rows.size() < 50) {
    throw Error("tune: only " + std::to_string(rows.size()) +
                " telemetry frames showed the axis moving; too few to identify it (is the telemetry arriving?)");
  }
  Eigen::MatrixXd a(rows.size(), 3);
  Eigen::VectorXd y(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    a.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
    y(static_cast<Eigen::Index>(i)) = torques[i];
  }
  const Eigen::Vector3d x = a.colPivHouseholderQr().solve(y);
  const double rms = std::sqrt((a * x - y).squaredNorm() / static_cast<double>(rows.size()));
  return {x(0), x(1), x(2), model.inertia_kgm2, 100 * rms / model.max_torque_Nm(), static_cast<int>(rows.size())};
}

}  // namespace

TuneReport tune_axis(device::HeadClient& head, int axis, const TuneOptions& options) {
  if (axis < 0 || axis >= device::kHeadAxes) throw InvalidArgument("tune: no axis " + std::to_string(axis));
  if (!(options.step_deg > 0) || !(options.bandwidth_rad_s > 0) || !(options.sine_peak_dps > 0) ||
      !(options.sine_hz > 0) || !(options.sine_seconds >= 1)) {
    throw InvalidArgument("tune: the step, bandwidth and sine must be positive and the sine at least 1 s");
  }
  TuneReport r{};
  r.axis = axis;
  r.axis_name = protocol::kAxisNames[axis];
  r.bandwidth_rad_s = options.bandwidth_rad_s;
  head.enable();

  home(head);
  device::AxisAngles_deg target{0, 0, 0};
  target[axis] = options.step_deg;
  head.start_recording();
  r.step_start_host_us = static_cast<double>(head.session().host_time_us());
  head.move_to(target);  // refused (InvalidArgument, naming the limit) beyond a soft limit
  const device::MoveResult moved = head.wait_settled(0.05);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the held tail
  r.step_samples = head.stop_recording();
  // t = 0: the first frame that shows the move.
  for (const auto& s : r.step_samples) {
    if (s.received_host_us >= r.step_start_host_us && in_motion(s, axis)) {
      r.step_start_host_us = s.host_time_us;
      break;
    }
  }
  r.step = step_figures(r.step_samples, axis, r.step_start_host_us, options.step_deg, moved.settle_ms);

  r.sine_run = pursue_sine(head, axis, options.sine_peak_dps, options.sine_hz, options.sine_seconds);
  r.sine = r.sine_run.figure();

  const device::AxisDrive running = head.axis_drive(axis);
  r.identified = identify(r, running.model);
  drive::AxisModel fitted = running.model;
  fitted.inertia_kgm2 = static_cast<float>(r.identified.inertia_kgm2);
  fitted.viscous_friction_Nms = static_cast<float>(std::max(0.0, r.identified.viscous_Nms));
  fitted.coulomb_friction_Nm = static_cast<float>(std::max(0.0, r.identified.coulomb_Nm));
  if (!(fitted.inertia_kgm2 > 0)) {
    throw Error("tune: the identified inertia is not positive (" + std::to_string(r.identified.inertia_kgm2) +
                " kg m^2): the telemetry does not fit a rigid axis; check the drive and encoder");
  }
  r.nominal_gains = running.gains;
  r.suggested_gains = drive::tune_for(fitted, static_cast<float>(options.bandwidth_rad_s));
  return r;
}

SvgPlot tune_plot(const TuneReport& r) {
  SvgPlot plot("headkit tune --axis " + r.axis_name);
  char line[240];
  std::snprintf(line, sizeof line,
                "step %.1f deg: rise (10-90%%) %.1f ms, settle (to 0.05 deg) %.1f ms, overshoot %.4f deg (%.2f%%)",
                r.step.amplitude_deg, r.step.rise_ms, r.step.settle_ms, r.step.overshoot_deg, r.step.overshoot_percent);
  plot.add_note(line);
  std::snprintf(line, sizeof line, "  steady-state error %.4f deg, worst following error while moving %.3f deg",
                r.step.steady_state_error_deg, r.step.max_following_error_deg);
  plot.add_note(line);
  std::snprintf(line, sizeof line,
                "sine %.0f deg/s at %.1f Hz: tracking error RMS %.4f deg, worst %.4f deg (after 0.5 s)",
                r.sine.peak_speed_dps, r.sine.frequency_hz, r.sine.rms_error_deg, r.sine.max_error_deg);
  plot.add_note(line);
  std::snprintf(
      line, sizeof line, "identified: inertia %.3g kg m^2 (nominal %.3g), viscous %.3g N m s, Coulomb %.3g N m",
      r.identified.inertia_kgm2, r.identified.model_inertia_kgm2, r.identified.viscous_Nms, r.identified.coulomb_Nm);
  plot.add_note(line);
  std::snprintf(line, sizeof line,
                "suggested at %.0f rad/s: position kp %.0f /s, velocity kp %.3g N m s, ki %.3g N m/rad",
                r.bandwidth_rad_s, r.suggested_gains.position_kp_per_s, r.suggested_gains.velocity_kp_Nms,
                r.suggested_gains.velocity_ki_Nm_per_rad);
  plot.add_note(line);

  PlotSeries step_target{"target", "#888888", {}, {}, true}, step_reference{"planned", "#2ca02c", {}, {}, true},
      step_position{"position", "#1f77b4", {}, {}}, step_effort{"effort", "#d62728", {}, {}};
  for (const auto& s : r.step_samples) {
    const double t_ms = (s.host_time_us - r.step_start_host_us) / 1e3;
    if (t_ms < -20) continue;
    const double p = position_deg(s, r.axis);
    step_target.x.push_back(t_ms);
    step_target.y.push_back(t_ms < 0 ? 0.0 : r.step.amplitude_deg);
    step_reference.x.push_back(t_ms);
    step_reference.y.push_back(p + protocol::deg_of_following_error(s.telemetry.following_error[r.axis]));
    step_position.x.push_back(t_ms);
    step_position.y.push_back(p);
    step_effort.x.push_back(t_ms);
    step_effort.y.push_back(s.telemetry.effort[r.axis]);
  }
  plot.add({"step: position", "ms from the move's start", "deg", {step_target, step_reference, step_position}});
  plot.add({"step: effort", "ms from the move's start", "% of rated torque", {step_effort}});

  PlotSeries sine_target{"target", "#888888", {}, {}, true}, sine_position{"position", "#1f77b4", {}, {}},
      sine_error{"error", "#9467bd", {}, {}}, sine_effort{"effort", "#d62728", {}, {}};
  const SineRun& run = r.sine_run;
  for (const auto& s : run.samples) {
    const double t_s = (s.host_time_us - run.start_host_us) / 1e6;
    if (t_s < 0 || t_s > run.seconds) continue;
    const double p = position_deg(s, r.axis), want = run.target_deg(s.host_time_us);
    sine_target.x.push_back(t_s);
    sine_target.y.push_back(want);
    sine_position.x.push_back(t_s);
    sine_position.y.push_back(p);
    sine_error.x.push_back(t_s);
    sine_error.y.push_back(p - want);
    sine_effort.x.push_back(t_s);
    sine_effort.y.push_back(s.telemetry.effort[r.axis]);
  }
  plot.add({"sine: position", "s", "deg", {sine_target, sine_position}});
  plot.add({"sine: tracking error", "s", "deg", {sine_error}});
  plot.add({"sine: effort", "s", "% of rated torque", {sine_effort}});
  return plot;
}

}  // namespace headkit::cli
