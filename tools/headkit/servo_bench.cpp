// SPDX-License-Identifier: MIT
#include "servo_bench.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <thread>

#include "headkit/drive_model.hpp"

namespace headkit::cli {
namespace {

using device::AxisAngles_deg;

}  // namespace

void home(device::HeadClient& head) {
  head.move_to({0, 0, 0});
  head.wait_settled(0.02);
}

std::vector<SaccadeFigure> bench_saccades(device::HeadClient& head) {
  std::vector<SaccadeFigure> out;
  for (int axis = 0; axis < device::kHeadAxes; ++axis) {
    // The bound from the drive the head reports it runs, not the one this host was built for.
    const drive::AxisModel model = head.axis_drive(axis).model;
    for (double amplitude : {10.0, 20.0}) {
      home(head);
      AxisAngles_deg target{0, 0, 0};
      target[axis] = amplitude;
      head.start_recording();
      head.move_to(target);
      const device::MoveResult r = head.wait_settled(0.05);
      const auto samples = head.stop_recording();
      double overshoot = 0;
      for (const auto& s : samples) {
        overshoot = std::max(overshoot, device::deg_of_steps(s.telemetry.position[axis]) - amplitude);
      }
      const double bound_ms = 1e3 * drive::time_optimal_bound_s(model, static_cast<float>(amplitude * kPi / 180));
      out.push_back({protocol::kAxisNames[axis], amplitude, r.settle_ms, overshoot, bound_ms});
    }
  }
  home(head);
  return out;
}

SineRun pursue_sine(device::HeadClient& head, int axis, double peak_dps, double frequency_hz, double seconds) {
  home(head);
  SineRun run;
  run.axis = axis;
  run.peak_dps = peak_dps;
  run.frequency_hz = frequency_hz;
  run.seconds = seconds;
  run.start_host_us = static_cast<double>(head.session().host_time_us()) + 5000.0;
  head.start_recording();
  const device::LateTargetWatch late(head.session());
  // Stream at 200 Hz (a fast camera's frame rate), each target stamped with the host
  // time it holds for: the firmware extrapolates with the velocity, so link latency and
  // jitter drop out. (QEMU's UART model takes only some 10-20 kB/s from a pty: 1 kHz of
  // 34-byte setpoints would queue up there and arrive ever later.)
  auto next = std::chrono::steady_clock::now();
  for (;;) {
    const double now = static_cast<double>(head.session().host_time_us());
    if (now > run.start_host_us + seconds * 1e6) break;
    const double at = std::max(now, run.start_host_us);
    AxisAngles_deg p{0, 0, 0}, v{0, 0, 0};
    p[axis] = now < run.start_host_us ? 0.0 : run.target_deg(at);
    v[axis] = now < run.start_host_us ? 0.0 : run.target_dps(at);
    head.track(p, v, at);
    next += std::chrono::milliseconds(5);
    std::this_thread::sleep_until(next);
  }
  run.samples = head.stop_recording();
  home(head);
  late.check("the sine on " + std::string(protocol::kAxisNames[axis]));  // no figure from a link behind
  return run;
}

double SineRun::target_deg(double host_us) const {
  const double w = 2 * kPi * frequency_hz;
  return peak_dps / w * std::sin(w * (host_us - start_host_us) * 1e-6);
}

double SineRun::target_dps(double host_us) const {
  return peak_dps * std::cos(2 * kPi * frequency_hz * (host_us - start_host_us) * 1e-6);
}

PursuitFigure SineRun::figure() const {
  double sum = 0, worst = 0;
  int n = 0;
  for (const auto& s : samples) {
    // After the start-up transient, while the target streams.
    if (s.host_time_us < start_host_us + 0.5e6 || s.host_time_us > start_host_us + seconds * 1e6) continue;
    const double e = device::deg_of_steps(s.telemetry.position[axis]) - target_deg(s.host_time_us);
    sum += e * e;
    worst = std::max(worst, std::fabs(e));
    ++n;
  }
  return {protocol::kAxisNames[axis], peak_dps, frequency_hz, n ? std::sqrt(sum / n) : NAN, worst};
}

std::vector<PursuitFigure> bench_pursuit(device::HeadClient& head, double peak_dps, double frequency_hz,
                                         double seconds) {
  std::vector<PursuitFigure> out;
  for (int axis = 0; axis < device::kHeadAxes; ++axis) {
    out.push_back(pursue_sine(head, axis, peak_dps, frequency_hz, seconds).figure());
  }
  return out;
}

TickFigure bench_tick(device::HeadClient& head, bool qemu) {
  head.session().request_stats();  // starts a fresh window
  // Saccades back and forth on all three axes, telemetry streaming: the working load.
  for (int i = 0; i < 6; ++i) {
    const double s = i % 2 ? -8.0 : 8.0;
    head.move_to({s, s, -s});
    head.wait_settled(0.05, std::chrono::seconds(10));
  }
  const protocol::Stats st = head.session().request_stats();
  home(head);
  TickFigure f{static_cast<double>(st.loop_time_mean_ns), static_cast<double>(st.loop_time_max_ns), qemu,
               static_cast<double>(st.loop_time_mean_ns) / 16800.0,
               qemu ? "qemu-system-arm -M mps2-an386 -icount shift=0 (1 ns = 1 instruction)" : "host clock (ns)"};
  return f;
}

}  // namespace headkit::cli
