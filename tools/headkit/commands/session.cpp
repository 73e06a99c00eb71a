// SPDX-License-Identifier: MIT
// session: the README's main job (vision_session.hpp runs it; this prints it). On the
// head given by --port / --sim / --qemu, or, with none, on the embedded default: the QEMU
// image when qemu-system-arm is here, else the native simulator. --camera-left /
// --camera-right FILE: where points land is measured through those calibrated cameras.
#include <sstream>

#include "arm_link.hpp"
#include "commands/commands.hpp"
#include "head_link.hpp"
#include "host_geometry.hpp"
#include "vision_session.hpp"

namespace headkit::cli {
namespace {

// Telemetry at 500 Hz: QEMU's UART model writes the pty a byte at a time, and at 1 kHz
// (46 kB/s) its main loop falls behind now and then, which delays the setpoints it
// receives too and, through the clock sync, the gaze; 500 Hz still gives a frame every
// 2 ms to measure the gaze with.
constexpr uint16_t kSessionTelemetryHz = 500;
struct SessionResult {
  std::string device;
  VisionSessionOptions options;
  VisionSessionReport report;
};

SessionResult run(const Context& ctx, VisionSessionOptions options) {
  options.left_camera = host_camera(ctx, Eye::left);  // a file it cannot take: said before connecting
  options.right_camera = host_camera(ctx, Eye::right);
  const Context on = with_default_head(ctx);
  auto head = connect_head(on, kSessionTelemetryHz);
  const std::string device = connected_head_description(on);
  std::unique_ptr<arm::ValArm> arm;
  if (ctx.arm()) {
    arm = connect_arm(ctx);
    options.arm = arm.get();
  }
  VisionSessionReport report = run_vision_session(*head, options);
  if (arm) report.path.source = connected_arm_description(ctx);
  options.arm = nullptr;  // not kept past the arm
  return {device, options, report};
}

Json location_json(const ValLocation& loc) { return loc.to_degrees(); }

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

Json hold_json(const GazeHoldFigure& h) {
  if (!h.measured()) {
    return {{"feed_forward", h.feed_forward},
            {"measured", false},
            {"not_measured_because", h.not_measured},
            {"late_refused", h.late_refused}};
  }
  return {
      {"feed_forward", h.feed_forward},
      {"measured", true},
      {"worst_px", {{"left", h.worst_left_px}, {"right", h.worst_right_px}}},
      {"rms_px", {{"left", h.rms_left_px}, {"right", h.rms_right_px}}},
      {"frames", h.frames},
      {"telemetry_latency_ms", {{"median", h.telemetry_latency_median_ms}, {"worst", h.telemetry_latency_worst_ms}}},
      {"stream_rate_hz",
       {{"asked", h.stream_rate.asked_hz},
        {"min", h.stream_rate.min_hz},
        {"median", h.stream_rate.median_hz},
        {"final", h.stream_rate.final_hz},
        {"cuts", h.stream_rate.cuts},
        {"reduced", h.stream_rate.reduced}}},
      {"late_refused", h.late_refused}};
}

Json to_json(const SessionResult& s) {
  const VisionSessionReport& r = s.report;
  Json fixations = Json::array(), holds = Json::array();
  for (const auto& f : r.fixations) fixations.push_back(fixation_json(f));
  for (const auto& h : r.holds) holds.push_back(hold_json(h));
  return {{"device", s.device},
          {"homed_ms", r.homed_ms},
          {"location", location_json(r.location)},
          {"fixations", fixations},
          {"gaze_hold",
           {{"target_lab_mm", vector_json(Eigen::VectorXd(r.held_target_lab_mm))},
            {"sway_seconds", s.options.sway_seconds},
            {"seconds", r.path.seconds},
            {"stream_hz", s.options.stream_hz},
            {"peak_flange_speed_mm_s", r.peak_flange_speed_mm_s},
            {"peak_flange_rate_dps", r.peak_flange_rate_dps},
            {"motion", r.path.source},
            {"sway",
             {{"start_flange_loc", location_json(r.path.start)},
              {"end_flange_loc", location_json(r.path.end)},
              {"extent_lab_mm",
               {{"min", vector_json(Eigen::VectorXd(r.path.min_lab_mm))},
                {"max", vector_json(Eigen::VectorXd(r.path.max_lab_mm))}}}}},
            {"arm_where",
             {{"hz", r.path.where_hz},
              {"best_round_trip_ms", r.path.where_round_trip_ms},
              {"dropped", r.path.where_dropped}}},
            {"runs", holds}}},
          {"after_hold", fixation_json(r.after_hold)}};
}

std::string fixation_line(const FixationFigure& f) {
  const Eigen::Vector3d& t = f.target_lab_mm;
  return "  (" + column(fixed(t.x(), 0), 5) + ", " + column(fixed(t.y(), 0), 5) + ", " + column(fixed(t.z(), 0), 5) +
         ")  " + column(fixed(f.target_deg[0], 2), 7) + " " + column(fixed(f.target_deg[1], 2), 7) + " " +
         column(fixed(f.target_deg[2], 2), 7) + "  " + column(fixed(f.settle_ms, 1), 7) + "  " +
         column(fixed(f.left_px, 3), 6) + "  " + column(fixed(f.right_px, 3), 6) + "  " +
         column(fixed(f.triangulation_error_mm, 2), 9) + "  " + column(fixed(f.depth_sd_mm, 2), 8) + "\n";
}

std::string location_text(const ValLocation& loc) {
  const auto v = loc.to_degrees();
  return "(" + fixed(v[0], 1) + ", " + fixed(v[1], 1) + ", " + fixed(v[2], 1) + " mm; " + fixed(v[3], 1) + ", " +
         fixed(v[4], 1) + ", " + fixed(v[5], 1) + " deg)";
}

std::string to_text(const SessionResult& s) {
  const VisionSessionReport& r = s.report;
  std::ostringstream text;
  text << "headkit session on " << s.device << "\n"
       << (s.options.arm != nullptr || r.path.where_hz > 0 ? "the PUMA (" + r.path.source + ") at "
                                                           : std::string("the simulated PUMA at "))
       << r.location << "\n";
  if (r.homed_ms > 0) text << "the head was not homed: homed all three axes in " << fixed(r.homed_ms, 0) << " ms\n";
  text << "\n"
       << "1. fixations (saccade settle to 0.05 deg; px: the point's distance from each image centre;\n"
       << "   error: triangulated back from the two images, pixels rounded to 1/16 px, vs the true point)\n"
       << "  LAB target (mm)        alt    az_L    az_R (deg)  settle ms  left px  right px  error mm  depth sd mm\n";
  for (const auto& f : r.fixations) text << fixation_line(f);
  const Eigen::Vector3d& held = r.held_target_lab_mm;
  text << "\n2. gaze held on (" << fixed(held.x(), 0) << ", " << fixed(held.y(), 0) << ", " << fixed(held.z(), 0)
       << ") while FLANGE moves for " << fixed(r.path.seconds, 1) << " s, " << r.path.source << " (peaks "
       << fixed(r.peak_flange_speed_mm_s, 0) << " mm/s, " << fixed(r.peak_flange_rate_dps, 0) << " deg/s),\n"
       << "   from FLANGE at " << location_text(r.path.start) << " to " << location_text(r.path.end) << ",\n"
       << "   its origin within x " << fixed(r.path.min_lab_mm.x(), 1) << ".." << fixed(r.path.max_lab_mm.x(), 1)
       << ", y " << fixed(r.path.min_lab_mm.y(), 1) << ".." << fixed(r.path.max_lab_mm.y(), 1) << ", z "
       << fixed(r.path.min_lab_mm.z(), 1) << ".." << fixed(r.path.max_lab_mm.z(), 1) << " mm (LAB);\n"
       << "   targets streamed at " << fixed(s.options.stream_hz, 0) << " Hz"
       << (r.path.where_hz > 0
               ? ", the arm's pose from WHERE at " + fixed(r.path.where_hz, 0) + " Hz (best round trip " +
                     fixed(r.path.where_round_trip_ms, 1) + " ms; " + std::to_string(r.path.where_dropped) +
                     " slower ones left out), extrapolated to each target"
               : std::string())
       << ":\n";
  for (const auto& h : r.holds) {
    if (!h.measured()) {
      text << "  "
           << column(h.feed_forward ? "with gaze-Jacobian feed-forward:" : "positions only (no feed-forward):", -34)
           << " not measured: " << h.not_measured << "\n";
      continue;
    }
    text << "  "
         << column(h.feed_forward ? "with gaze-Jacobian feed-forward:" : "positions only (no feed-forward):", -34)
         << " worst " << column(fixed(h.worst_left_px, 2), 6) << " px (left) " << column(fixed(h.worst_right_px, 2), 6)
         << " px (right), RMS " << column(fixed(h.rms_left_px, 2), 6) << " / " << column(fixed(h.rms_right_px, 2), 6)
         << " px, " << h.frames << " frames (telemetry " << fixed(h.telemetry_latency_median_ms, 1)
         << " ms late, worst " << fixed(h.telemetry_latency_worst_ms, 1) << ")\n";
    if (h.stream_rate.reduced) {
      text << "    taken at a reduced rate: the link fell behind, targets went out at "
           << fixed(h.stream_rate.min_hz, 0) << "-" << fixed(h.stream_rate.asked_hz, 0) << " Hz (median "
           << fixed(h.stream_rate.median_hz, 0) << ", " << h.late_refused << " refused as late), so this is not the "
           << fixed(h.stream_rate.asked_hz, 0) << " Hz figure\n";
    }
  }
  text << "\n3. the held point triangulated after the motion:\n" << fixation_line(r.after_hold);
  return text.str();
}

}  // namespace

void add_session_command(CLI::App& app, Context& ctx) {
  auto options = std::make_shared<VisionSessionOptions>();
  auto* cmd = app.add_subcommand(
      "session",
      "the main job: fixate LAB points, hold a point while the arm sways, triangulate; on the simulated "
      "head (QEMU image, else headkit-sim) unless --port / --sim / --qemu says otherwise");
  cmd->add_option("--sway-seconds", options->sway_seconds, "how long the arm sways (whole cycles of 1 s)")
      ->check(CLI::Range(0.5, 30.0));
  cmd->add_option("--arm-speed", options->arm_speed_percent,
                  "with --arm-port / --arm-sim: the hold runs on the arm's own straight MOVES at this SPEED (percent "
                  "of VAL's top speed) instead of the synthetic sway")
      ->check(CLI::Range(1.0, 100.0));
  cmd->add_option("--stream-hz", options->stream_hz, "pursuit targets per second while the arm sways")
      ->check(CLI::Range(20.0, 1000.0));
  add_camera_file_options(cmd, ctx);
  cmd->callback([&ctx, options] { ctx.print(run(ctx, *options)); });
}

}  // namespace headkit::cli
