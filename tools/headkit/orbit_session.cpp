// SPDX-License-Identifier: MIT
#include "orbit_session.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "headkit/angles.hpp"
#include "headkit/arm/arm_motion.hpp"
#include "headkit/arm/val_flange_feed.hpp"
#include "headkit/error.hpp"
#include "headkit/puma_ik.hpp"
#include "vision_session.hpp"

namespace headkit::cli {
namespace {

constexpr double kTail_s = 0.5;  // held on at rest after the orbit's expected end
constexpr std::size_t kPosesFirst = 8;

// What WHERE's poses say of the orbit: TOOL's origin on the point, FLANGE on the arc and
// facing the point, the turn, the peak speed.
void judge_orbit(const std::vector<arm::TimedFlange>& poses, double from_s, const arm::OrbitPlan& plan,
                 OrbitReport& report) {
  const Eigen::Vector3d p = plan.point.vector();
  const Eigen::Vector3d start_side = plan.start_flange.translation() - p;
  const arm::TimedFlange* last = nullptr;
  for (const arm::TimedFlange& f : poses) {
    if (f.host_s < from_s) continue;
    const Eigen::Vector3d origin = f.pose.translation();
    const Eigen::Vector3d tool_origin = origin + plan.radius_mm * f.pose.rotation().col(2);
    report.tool_off_point_mm = std::max(report.tool_off_point_mm, (tool_origin - p).norm());
    const Eigen::Vector3d from_point = origin - p;
    const double level_mm = std::hypot(from_point.x(), from_point.y());
    report.off_arc_mm = std::max(report.off_arc_mm, std::hypot(level_mm - plan.radius_mm, from_point.z()));
    const Eigen::Vector3d z = f.pose.rotation().col(2), to_point = -from_point.normalized();
    const double facing_rad = std::atan2(z.cross(to_point).norm(), z.dot(to_point));
    report.facing_error_deg = std::max(report.facing_error_deg, rad_to_deg(facing_rad));
    if (last != nullptr && f.host_s > last->host_s) {
      const double speed = (origin - last->pose.translation()).norm() / (f.host_s - last->host_s);
      report.peak_speed_mm_s = std::max(report.peak_speed_mm_s, speed);
    }
    last = &f;
  }
  if (last != nullptr) {
    const Eigen::Vector3d end_side = last->pose.translation() - p;
    report.turned_deg = rad_to_deg(std::atan2(start_side.x() * end_side.y() - start_side.y() * end_side.x(),
                                              start_side.x() * end_side.x() + start_side.y() * end_side.y()));
  }
}

OrbitReport orbit_with_remote_tool(device::HeadClient& head, arm::ValArm& val, const HeadGeometry& geometry,
                                   const OrbitOptions& options) {
  const PumaParameters puma = PumaParameters::puma760();
  OrbitReport report;
  val.set_tool(null_tool_location());
  const arm::ValWhere now = val.where();
  const Pose<Lab, Flange> flange_now = t6_from_joints(puma, now.joints) * flange_in_t6();
  const Point<Lab> point(options.point_lab_mm);
  report.plan = arm::plan_orbit(point, options.radius_mm, deg_to_rad(options.turn_deg), flange_now);
  const arm::OrbitPlan& plan = report.plan;

  // Before anything moves: the start in the arm's reach, and the orbit from it followable.
  const Pose<Lab, T6> start_t6(plan.start_flange.transform() * flange_in_t6().transform().inverse());
  const IkSolution start = nearest_solution(puma, start_t6, now.joints);
  const Pose<Lab, T6> goal_t6 = t6_in_lab(tool_in_lab(plan.goal), plan.remote_tool);
  const double speed = options.speed_percent / 100.0;
  report.expected_s = arm::ArmMotion::straight_move(puma, start.joints, goal_t6, arm::ArmSpeedLimits::puma760(), speed,
                                                    plan.remote_tool)
                          .duration_s();
  report.seconds = report.expected_s + kTail_s;

  report.homed_ms = enable_and_home(head);
  val.speed(options.speed_percent);
  val.move_joints(start.joints);
  val.set_tool(relative_location_of(plan.remote_tool));

  auto feed = std::make_unique<arm::ValFlangeFeed>(val, puma);
  feed->wait_for_poses(kPosesFirst);
  device::GazeHoldOptions hold;
  hold.stream_hz = options.stream_hz;
  hold.feed_forward = true;
  double began_s = 0;
  head.start_recording();
  device::GazeHoldRun run;
  try {
    run = device::hold_gaze_following(head, geometry, point, feed->extrapolated_on(head), report.seconds, hold,
                                      [&val, &plan, &began_s] {
                                        began_s = arm::ValArm::now_s();
                                        val.move(arm::ValMotion::straight, plan.goal);
                                      });
  } catch (...) {
    head.stop_recording();
    throw;
  }
  const auto samples = head.stop_recording();
  // The arm's orbit judged to its end: a controller slower than the simulated limits the
  // hold's length came from is still moving.
  val.wait_until_at_rest();
  report.where_hz = feed->polls_per_s();
  report.where_round_trip_ms = val.best_round_trip_s() * 1e3;
  feed->stop();
  const device::FlangeAtHostTime truth = feed->interpolated_on(head);
  const device::GazeError left = device::gaze_error_following(samples, geometry, options.left_camera, point, truth,
                                                              run.start_host_us, report.seconds);
  const device::GazeError right = device::gaze_error_following(samples, geometry, options.right_camera, point, truth,
                                                               run.start_host_us, report.seconds);
  if (left.left_px.empty()) throw device::DeviceTimeout("no telemetry arrived while the arm orbited");
  report.worst_left_px = left.worst_left_px();
  report.rms_left_px = left.rms_left_px();
  report.worst_right_px = right.worst_right_px();
  report.rms_right_px = right.rms_right_px();
  report.frames = static_cast<int>(left.left_px.size());
  report.late_refused = run.late_refused;
  judge_orbit(feed->track().samples(), began_s, plan, report);
  return report;
}

}  // namespace

OrbitReport run_orbit(device::HeadClient& head, arm::ValArm& val, const HeadGeometry& geometry,
                      const OrbitOptions& options) {
  try {
    OrbitReport r = orbit_with_remote_tool(head, val, geometry, options);
    val.set_tool(null_tool_location());
    return r;
  } catch (...) {
    // TOOL back to NULLTOOL whatever happened (a later command's locations assume it);
    // the first error is the one reported.
    try {
      val.abort();
      val.wait_until_at_rest();
      val.set_tool(null_tool_location());
    } catch (...) {
    }
    throw;
  }
}

}  // namespace headkit::cli
