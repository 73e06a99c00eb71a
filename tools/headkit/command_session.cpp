// session: the README's main job. On the head given by --port / --sim / --qemu, or, with
// none, on the embedded default: the QEMU image when qemu-system-arm is here, else the
// native simulator.
#include <cstdio>
#include <sstream>

#include "command.hpp"
#include "device_process.hpp"
#include "vision_session.hpp"

namespace headkit::cli {
namespace {

// Telemetry at 500 Hz: QEMU's UART model writes the pty a byte at a time, and at 1 kHz
// (46 kB/s) its main loop falls behind now and then, which delays the setpoints it
// receives too and, through the clock sync, the gaze; 500 Hz still gives a frame every
// 2 ms to measure the gaze with.
constexpr uint16_t kSessionTelemetryHz = 500;

Json fixation_json(const FixationFigure& f) {
  return {{"target_lab_mm", vector_json(Eigen::VectorXd(f.target_lab_mm))},
          {"target_deg", f.target_deg},
          {"reached_deg", f.reached_deg},
          {"settle_ms", f.settle_ms},
          {"reprojection_px", {{"left", f.left_px}, {"right", f.right_px}}},
          {"triangulated_lab_mm", vector_json(Eigen::VectorXd(f.triangulated_lab_mm))},
          {"triangulation_error_mm", f.triangulation_error_mm},
          {"depth_sd_mm", f.depth_sd_mm}};
}

std::string fixation_line(const FixationFigure& f) {
  char line[200];
  std::snprintf(line, sizeof line, "  (%5.0f, %5.0f, %5.0f)  %7.2f %7.2f %7.2f  %7.1f  %6.3f  %6.3f  %9.2f  %8.2f\n",
                f.target_lab_mm.x(), f.target_lab_mm.y(), f.target_lab_mm.z(), f.target_deg[0], f.target_deg[1],
                f.target_deg[2], f.settle_ms, f.left_px, f.right_px, f.triangulation_error_mm, f.depth_sd_mm);
  return line;
}

}  // namespace

void add_session_command(CLI::App& app, Context& ctx) {
  auto options = std::make_shared<VisionSessionOptions>();
  auto* cmd = app.add_subcommand(
      "session", "the main job: fixate LAB points, hold a point while the arm sways, triangulate; on the simulated "
                 "head (QEMU image, else headkit-sim) unless --port / --sim / --qemu says otherwise");
  cmd->add_option("--sway-seconds", options->sway_seconds, "how long the arm sways (whole cycles of 1 s)")
      ->check(CLI::Range(0.5, 30.0));
  cmd->add_option("--stream-hz", options->stream_hz, "pursuit targets per second while the arm sways")
      ->check(CLI::Range(20.0, 1000.0));
  cmd->callback([&ctx, options] {
    Context on = ctx;
    if (!on.device()) {
      // No head named: the embedded default.
      on.qemu = DeviceProcess::available(DeviceProcess::Kind::qemu);
      on.sim = !on.qemu;
    }
    auto head = connect_head(on, kSessionTelemetryHz);
    const std::string device = connected_head_description(on);
    const VisionSessionReport r = run_vision_session(*head, *options);

    std::ostringstream text;
    text << "headkit session on " << device << "\nthe simulated PUMA at " << r.location << "\n\n"
         << "1. fixations (saccade settle to 0.05 deg; px: the point's distance from each image centre;\n"
         << "   error: triangulated back from the two images, pixels rounded to 1/16 px, vs the true point)\n"
         << "  LAB target (mm)        alt    az_L    az_R (deg)  settle ms  left px  right px  error mm  depth sd mm\n";
    Json fixations = Json::array();
    for (const auto& f : r.fixations) {
      text << fixation_line(f);
      fixations.push_back(fixation_json(f));
    }
    char line[240];
    std::snprintf(line, sizeof line,
                  "\n2. gaze held on (%.0f, %.0f, %.0f) while FLANGE sways for %.1f s (peaks %.0f mm/s, %.0f deg/s),\n"
                  "   targets streamed at %.0f Hz:\n",
                  r.held_target_lab_mm.x(), r.held_target_lab_mm.y(), r.held_target_lab_mm.z(), options->sway_seconds,
                  r.peak_flange_speed_mm_s, r.peak_flange_rate_dps, options->stream_hz);
    text << line;
    Json holds = Json::array();
    for (const auto& h : r.holds) {
      std::snprintf(line, sizeof line,
                    "  %-34s worst %6.2f px (left) %6.2f px (right), RMS %6.2f / %6.2f px, %d frames"
                    " (telemetry %.1f ms late, worst %.1f)\n",
                    h.feed_forward ? "with gaze-Jacobian feed-forward:" : "positions only (no feed-forward):",
                    h.worst_left_px, h.worst_right_px, h.rms_left_px, h.rms_right_px, h.frames,
                    h.telemetry_latency_median_ms, h.telemetry_latency_worst_ms);
      text << line;
      holds.push_back({{"feed_forward", h.feed_forward},
                       {"worst_px", {{"left", h.worst_left_px}, {"right", h.worst_right_px}}},
                       {"rms_px", {{"left", h.rms_left_px}, {"right", h.rms_right_px}}},
                       {"frames", h.frames},
                       {"telemetry_latency_ms",
                        {{"median", h.telemetry_latency_median_ms}, {"worst", h.telemetry_latency_worst_ms}}}});
    }
    text << "\n3. the held point triangulated after the sway:\n" << fixation_line(r.after_hold);
    ctx.emit(Json{{"device", device},
                  {"location", r.location.to_degrees()},
                  {"fixations", fixations},
                  {"gaze_hold",
                   {{"target_lab_mm", vector_json(Eigen::VectorXd(r.held_target_lab_mm))},
                    {"sway_seconds", options->sway_seconds},
                    {"stream_hz", options->stream_hz},
                    {"peak_flange_speed_mm_s", r.peak_flange_speed_mm_s},
                    {"peak_flange_rate_dps", r.peak_flange_rate_dps},
                    {"runs", holds}}},
                  {"after_hold", fixation_json(r.after_hold)}},
             text.str());
  });
}

}  // namespace headkit::cli
