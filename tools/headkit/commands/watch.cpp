// SPDX-License-Identifier: MIT
// watch [--speed D] [--jump D] [--sway D] [--delay-ms M] [--seconds S] [--fps F] [--size PX]
//       [--no-predictor] [--no-vestibular] [--record FILE.avi] [--frames DIR]: the visual loop as a demo
//       (watch_session.hpp).
// On the head given (--port / --sim / --qemu), else QEMU where it runs, else headkit-sim.
#include <cmath>
#include <sstream>

#include "commands/commands.hpp"
#include "head_link.hpp"
#include "headkit/robot_state.hpp"
#include "watch_session.hpp"

namespace headkit::cli {
namespace {

constexpr uint16_t kWatchTelemetryHz = 500;  // as session's: QEMU's UART carries it

struct WatchResult {
  std::string device;
  WatchOptions options;
  WatchReport report;
};

// NaN (it did not happen, or nothing to measure it on) as null.
Json nan_as_null(double v) { return std::isnan(v) ? Json(nullptr) : Json(v); }

Json to_json(const WatchResult& r) {
  const vision::GazeLoopFigures& f = r.report.figures;
  Json j = {{"device", r.device},
            {"speed_deg_s", r.options.speed_deg_s},
            {"visual_delay_ms", r.options.delay_ms},
            {"frame_hz", r.options.frame_hz},
            {"predictor", r.options.predictor},
            {"homed_ms", r.report.homed_ms},
            {"frames", f.frames},
            {"lost_frames", f.lost_frames},
            {"saccades", f.saccades},
            {"retinal_px",
             {{"rms", f.rms_px},
              {"worst", f.worst_px},
              {"first_half_rms", f.first_half_rms_px},
              {"second_half_rms", f.second_half_rms_px}}},
            {"vergence_depth_mm", f.median_depth_mm},
            {"vergence",
             {{"rms_deg", nan_as_null(r.report.vergence.rms_deg)},
              {"axes_meet_at_mm", nan_as_null(r.report.vergence.axes_meet_at_mm)},
              {"ball_at_mm", nan_as_null(r.report.vergence.target_at_mm)}}},
            {"jump_deg", r.options.jump_deg},
            {"sway_deg_s", r.options.sway_deg_s},
            {"vestibular", r.options.vestibular},
            {"dropped_frames", r.report.dropped}};
  if (r.options.jump_deg != 0) {
    j["saccade_latency_ms"] = {{"commanded", nan_as_null(r.report.saccade.commanded_ms)},
                               {"on_target", nan_as_null(r.report.saccade.on_target_ms)}};
  }
  if (!r.options.record_path.empty())
    j["record"] = {{"file", r.options.record_path}, {"frames", r.report.recorded_frames}};
  if (!r.report.frame_files.empty()) j["frame_files"] = r.report.frame_files;
  return j;
}

std::string to_text(const WatchResult& r) {
  const vision::GazeLoopFigures& f = r.report.figures;
  std::ostringstream s;
  s << "headkit watch on " << r.device << ": ";
  if (r.options.jump_deg != 0) s << "a still ball jumping " << fixed(r.options.jump_deg, 0) << " deg half-way, ";
  else s << "a ball circling at " << fixed(r.options.speed_deg_s, 0) << " deg/s, ";
  if (r.options.sway_deg_s > 0) {
    s << "FLANGE swaying at up to " << fixed(r.options.sway_deg_s, 0) << " deg/s ("
      << (r.options.vestibular ? "vestibular feed-forward" : "vision alone") << "), ";
  }
  s << fixed(r.options.delay_ms, 0) << " ms of visual delay, " << fixed(r.options.frame_hz, 0) << " Hz, "
    << (r.options.predictor ? "with the predictor" : "delay-free (no predictor)") << "\n";
  if (r.report.homed_ms > 0)
    s << "the head was not homed: homed all three axes in " << fixed(r.report.homed_ms, 0) << " ms\n";
  s << "retinal error over " << f.frames << " frames: RMS " << fixed(f.rms_px, 2) << " px, worst "
    << fixed(f.worst_px, 2) << " px (first half " << fixed(f.first_half_rms_px, 2) << ", second "
    << fixed(f.second_half_rms_px, 2) << "); target lost in " << f.lost_frames << " frames; " << f.saccades
    << " saccades; " << r.report.dropped << " frames dropped\n";
  const vision::VergenceFigures& vergence = r.report.vergence;
  s << "vergence: " << fixed(vergence.rms_deg, 3) << " deg RMS from the ball's; the eyes' axes meet at "
    << fixed(vergence.axes_meet_at_mm, 0) << " mm, the ball at " << fixed(vergence.target_at_mm, 0) << " mm (median)\n";
  if (r.options.jump_deg != 0) {
    const auto ms = [](double v) { return std::isnan(v) ? std::string("never") : fixed(v, 0) + " ms"; };
    s << "saccade after the frame that showed the jump: commanded " << ms(r.report.saccade.commanded_ms)
      << ", both eyes on the ball " << ms(r.report.saccade.on_target_ms) << "\n";
  }
  if (!r.options.record_path.empty()) {
    s << "recorded " << r.report.recorded_frames << " frames of both views to " << r.options.record_path << "\n";
  }
  for (const std::string& file : r.report.frame_files) s << "frame: " << file << "\n";
  return s.str();
}

}  // namespace

void add_watch_command(CLI::App& app, Context& ctx) {
  auto options = std::make_shared<WatchOptions>();
  auto no_predictor = std::make_shared<bool>(false);
  auto no_vestibular = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("watch",
                                 "the visual loop as a demo: simulated cameras on the head's telemetry, a ball "
                                 "circling the eyes or jumping, FLANGE still or swaying: pursuit, saccades, vergence "
                                 "and the vestibulo-ocular behaviour from the images alone");
  cmd->add_option("--speed", options->speed_deg_s, "the ball's rate about the eyes, deg/s");
  cmd->add_option("--jump", options->jump_deg, "the ball stands still and jumps this far sideways half-way, deg");
  cmd->add_option("--sway", options->sway_deg_s, "FLANGE sways under the head at this peak rate, deg/s");
  cmd->add_flag("--no-vestibular", *no_vestibular, "no feed-forward of FLANGE's motion: vision alone corrects it");
  cmd->add_option("--delay-ms", options->delay_ms, "the visual delay, ms (exposure / 2 + transport)");
  cmd->add_option("--seconds", options->seconds, "how long the ball circles");
  cmd->add_option("--fps", options->frame_hz, "the cameras' frame rate");
  cmd->add_option("--size", options->size_px, "each eye's image, px a side (the report's field of view)");
  cmd->add_flag("--no-predictor", *no_predictor, "the delay-free controller: read each image as if it showed now");
  cmd->add_option("--record", options->record_path, "write both views, marked, as an MJPEG .avi");
  cmd->add_option("--frames", options->frames_dir, "write frames 15, 45 and 75, marked, as PNGs into this folder");
  cmd->callback([&ctx, options, no_predictor, no_vestibular] {
    WatchResult r;
    r.options = *options;
    r.options.predictor = !*no_predictor;
    r.options.vestibular = !*no_vestibular;
    validate(r.options);
    const Context on = with_default_head(ctx);
    auto head = connect_head(on, kWatchTelemetryHz);
    r.device = connected_head_description(on);
    const RobotConfig robot;
    r.report = run_watch(*head, robot.head().geometry(), r.options);
    ctx.print(r);
  });
}

}  // namespace headkit::cli
