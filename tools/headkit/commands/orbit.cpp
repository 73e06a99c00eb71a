// SPDX-License-Identifier: MIT
// orbit X Y Z --radius R --degrees D [--speed PERCENT]: the report's section 3.2, TOOL as
// a remote point (orbit_session.hpp). Needs the arm (--arm-port / --arm-sim) and a head
// (--port / --sim / --qemu, or the embedded default as session takes it). Prints the
// orbit the arm kept and the eyes' pixel error on the point while it did.
#include <sstream>

#include "arm_link.hpp"
#include "commands/commands.hpp"
#include "head_link.hpp"
#include "headkit/error.hpp"
#include "host_geometry.hpp"
#include "orbit_session.hpp"

namespace headkit::cli {
namespace {

constexpr uint16_t kOrbitTelemetryHz = 500;  // as session's: QEMU's UART carries it

struct OrbitResult {
  std::string device, arm;
  OrbitOptions options;
  OrbitReport report;
};

Json to_json(const OrbitResult& r) {
  const OrbitReport& o = r.report;
  return {{"device", r.device},
          {"arm", r.arm},
          {"point_lab_mm", vector_json(Eigen::VectorXd(r.options.point_lab_mm))},
          {"radius_mm", r.options.radius_mm},
          {"degrees", r.options.turn_deg},
          {"speed_percent", r.options.speed_percent},
          {"homed_ms", o.homed_ms},
          {"remote_tool", relative_location_of(o.plan.remote_tool).to_degrees()},
          {"start_location", o.plan.start.to_degrees()},
          {"goal_location", o.plan.goal.to_degrees()},
          {"seconds", o.seconds},
          {"orbit",
           {{"turned_deg", o.turned_deg},
            {"tool_off_point_mm", o.tool_off_point_mm},
            {"off_arc_mm", o.off_arc_mm},
            {"facing_error_deg", o.facing_error_deg},
            {"peak_flange_speed_mm_s", o.peak_speed_mm_s}}},
          {"arm_where", {{"hz", o.where_hz}, {"best_round_trip_ms", o.where_round_trip_ms}}},
          {"gaze",
           {{"worst_px", {{"left", o.worst_left_px}, {"right", o.worst_right_px}}},
            {"rms_px", {{"left", o.rms_left_px}, {"right", o.rms_right_px}}},
            {"frames", o.frames},
            {"late_refused", o.late_refused}}}};
}

std::string to_text(const OrbitResult& r) {
  const OrbitReport& o = r.report;
  const Eigen::Vector3d& p = r.options.point_lab_mm;
  std::ostringstream s;
  s << "headkit orbit on " << r.device << ", the PUMA on " << r.arm << "\n"
    << "TOOL redefined as the point (" << fixed(p.x(), 0) << ", " << fixed(p.y(), 0) << ", " << fixed(p.z(), 0)
    << ") mm, " << fixed(r.options.radius_mm, 0) << " mm ahead of FLANGE; DO MOVES turned it "
    << fixed(r.options.turn_deg, 1) << " deg about LAB Z at SPEED " << fixed(r.options.speed_percent, 0) << "\n";
  if (o.homed_ms > 0) s << "the head was not homed: homed all three axes in " << fixed(o.homed_ms, 0) << " ms\n";
  s << "the arm (from WHERE at " << fixed(o.where_hz, 0) << " Hz): turned " << fixed(o.turned_deg, 2)
    << " deg, TOOL's origin within " << fixed(o.tool_off_point_mm, 2) << " mm of the point, FLANGE within "
    << fixed(o.off_arc_mm, 2) << " mm of the arc and " << fixed(o.facing_error_deg, 3)
    << " deg of facing the point, peak " << fixed(o.peak_speed_mm_s, 0) << " mm/s\n"
    << "the eyes on the point over " << fixed(o.seconds, 2) << " s (" << o.frames
    << " frames, with gaze-Jacobian feed-forward): worst " << fixed(o.worst_left_px, 2) << " px (left) "
    << fixed(o.worst_right_px, 2) << " px (right), RMS " << fixed(o.rms_left_px, 2) << " / " << fixed(o.rms_right_px, 2)
    << " px\n";
  return s.str();
}

}  // namespace

void add_orbit_command(CLI::App& app, Context& ctx) {
  auto options = std::make_shared<OrbitOptions>();
  auto* cmd = app.add_subcommand("orbit",
                                 "the arm orbits the head about a LAB point (TOOL redefined as the point, the report's "
                                 "section 3.2) while the eyes hold it; needs --arm-port / --arm-sim");
  cmd->add_option("X", options->point_lab_mm.x(), "the point, LAB mm")->required();
  cmd->add_option("Y", options->point_lab_mm.y(), "mm")->required();
  cmd->add_option("Z", options->point_lab_mm.z(), "mm")->required();
  cmd->add_option("--radius", options->radius_mm, "FLANGE's distance from the point, mm")->required();
  cmd->add_option("--degrees", options->turn_deg, "the turn about LAB Z through the point (+ anticlockwise from above)")
      ->required()
      ->check(CLI::Range(-180.0, 180.0));
  cmd->add_option("--speed", options->speed_percent, "VAL's SPEED for the orbit, percent")
      ->check(CLI::Range(1.0, 100.0));
  add_camera_file_options(cmd, ctx);
  cmd->callback([&ctx, options] {
    if (!ctx.arm()) throw InvalidArgument("orbit moves the arm: give --arm-port PORT or --arm-sim");
    OrbitResult r;
    r.options = *options;
    r.options.left_camera = host_camera(ctx, Eye::left);
    r.options.right_camera = host_camera(ctx, Eye::right);
    const Context on = with_default_head(ctx);
    auto head = connect_head(on, kOrbitTelemetryHz);
    r.device = connected_head_description(on);
    auto arm = connect_arm(ctx);
    r.arm = connected_arm_description(ctx);
    const RobotConfig robot;
    r.report = run_orbit(*head, *arm, robot.head().geometry(), r.options);
    ctx.print(r);
  });
}

}  // namespace headkit::cli
