// SPDX-License-Identifier: MIT
#include "vision_session.hpp"
#include <chrono>

#include <algorithm>
#include <cmath>
#include <limits>

#include "headkit/aiming.hpp"
#include "headkit/angles.hpp"
#include "headkit/arm/val_flange_feed.hpp"
#include "headkit/error.hpp"

namespace headkit::cli {
namespace {

using device::degrees_of;
using device::positions_of;
using device::radians_of;

Pixel detected(const Pixel& p, double resolution_px) {
  return Pixel(std::round(p.x() / resolution_px) * resolution_px, std::round(p.y() / resolution_px) * resolution_px);
}

// Where the point lands in each eye at the angles the head reached, and the point
// triangulated back from those (detector-rounded) pixels.
FixationFigure measure(const HeadGeometry& geometry, const Pose<Lab, Flange>& flange, const Eigen::Vector3d& lab,
                       const device::AxisAngles_deg& reached_deg, const VisionSessionOptions& options) {
  const Intrinsics& left_camera = options.left_camera;
  const Intrinsics& right_camera = options.right_camera;
  const double resolution_px = options.detector_resolution_px;
  const Point<Lab> target(lab);
  const HeadAngles reached = radians_of(reached_deg);
  const Pixel left = project(left_camera, flange * cam_pos<Eye::left>(geometry, reached), target);
  const Pixel right = project(right_camera, flange * cam_pos<Eye::right>(geometry, reached), target);
  const StereoRig rig(geometry, reached, left_camera, right_camera);
  StereoOptions stereo;
  stereo.pixel_sigma_px = resolution_px / std::sqrt(12.0);  // rounding noise
  const Triangulated<Lab> s = expressed_in(flange, rig.triangulate(StereoMethod::optimal, detected(left, resolution_px),
                                                                   detected(right, resolution_px), stereo));
  FixationFigure f{};
  f.target_lab_mm = lab;
  f.reached_deg = reached_deg;
  f.left_px = (left - Pixel(left_camera.centre_x_px, left_camera.centre_y_px)).norm();
  f.right_px = (right - Pixel(right_camera.centre_x_px, right_camera.centre_y_px)).norm();
  f.triangulated_lab_mm = s.point.vector();
  f.triangulation_error_mm = (s.point - target).norm();
  // Depth: along the cyclopean gaze, from the flange's view of the point.
  const Eigen::Vector3d gaze = (target.vector() - flange.origin().vector()).normalized();
  f.depth_sd_mm = std::sqrt(gaze.dot(s.covariance_mm2 * gaze));
  return f;
}

ValLocation flange_location(const Pose<Lab, Flange>& flange) {
  return location_of(Pose<Lab, Tool>(flange.transform()));
}

// The motion's extent and peak speeds over [start, start + seconds], each millisecond.
void describe(const device::FlangeAtHostTime& flange, double start_host_us, double seconds, FlangePath& path,
              VisionSessionReport& report) {
  constexpr double kSampling_us = 1000;
  path.seconds = seconds;
  path.start = flange_location(flange(start_host_us).pose);
  path.end = flange_location(flange(start_host_us + seconds * 1e6).pose);
  path.min_lab_mm = path.max_lab_mm = flange(start_host_us).pose.translation();
  report.peak_flange_speed_mm_s = report.peak_flange_rate_dps = 0;
  for (double t_us = start_host_us; t_us <= start_host_us + seconds * 1e6; t_us += kSampling_us) {
    const device::FlangeState s = flange(t_us);
    path.min_lab_mm = path.min_lab_mm.cwiseMin(s.pose.translation());
    path.max_lab_mm = path.max_lab_mm.cwiseMax(s.pose.translation());
    report.peak_flange_speed_mm_s = std::max(report.peak_flange_speed_mm_s, s.twist.linear_mm_s.norm());
    report.peak_flange_rate_dps = std::max(report.peak_flange_rate_dps, rad_to_deg(s.twist.angular_rad_s.norm()));
  }
}

struct ArmHold {
  device::GazeHoldRun run;
  device::FlangeAtHostTime truth;
  FlangePath path;
};

// One hold on the arm: to the path's start, WHERE polled into a track, the hold fed by
// the track extrapolated, the MOVES started as the hold begins; the truth afterwards is
// the same track interpolated. Recording runs from just before the hold.
ArmHold hold_on_arm(device::HeadClient& head, const HeadGeometry& geometry, const Point<Lab>& held,
                    const VisionSessionOptions& options, const device::GazeHoldOptions& hold,
                    const JointAngles& start_joints) {
  constexpr int kPosesFirst = 8;  // the velocity fit has poses to work with before the hold
  arm::ValArm& val = *options.arm;
  // Back to the start by its joints: the path may have ended in another configuration
  // (through the wrist's singularity, FLIP), from which a MOVE to the start's location,
  // keeping it, would need J4 past its limit.
  val.wait_until_at_rest();
  val.move_joints(start_joints);
  ArmHold out;
  auto feed = std::make_unique<arm::ValFlangeFeed>(val, PumaParameters::puma760());
  feed->wait_for_poses(kPosesFirst);
  head.start_recording();
  out.run = device::hold_gaze_following(head, geometry, held, feed->extrapolated_on(head), options.arm_hold_seconds,
                                        hold,
                                        [&val, &options] { val.move(arm::ValMotion::straight, options.arm_path_end); });
  out.path.where_hz = feed->polls_per_s();
  out.path.where_round_trip_ms = val.best_round_trip_s() * 1e3;
  out.path.where_dropped = feed->dropped();
  out.path.source = "the arm (" + val.port_name() + ")";
  feed->stop();
  out.truth = feed->interpolated_on(head);  // the poses as taken; it keeps the track
  return out;
}

}  // namespace

std::vector<Eigen::Vector3d> VisionSessionOptions::default_targets() {
  // LAB points ahead of the head at INIT (it looks down LAB +Y): near, far, left, right,
  // up and down, so every axis saccades both ways.
  return {{650, 1500, 975}, {400, 900, 800}, {900, 1200, 1150}, {650, 700, 760}, {900, 4000, 1200}, {450, 2000, 1100}};
}

device::SwayMotion VisionSessionOptions::default_sway() {
  device::SwayMotion m;
  m.centre = RobotConfig().flange_in_lab();  // INIT
  m.direction = Eigen::Vector3d(1, 0.3, 0.5).normalized();
  m.peak_speed_mm_s = 500;
  m.axis = Eigen::Vector3d(0.6, 0, 0.8).normalized();
  m.peak_rate_rad_s = deg_to_rad(100);
  m.frequency_hz = 1;
  return m;
}

double enable_and_home(device::HeadClient& head) {
  head.enable();
  if (head.homed()) return 0;
  const auto start = std::chrono::steady_clock::now();
  head.home();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

VisionSessionReport run_vision_session(device::HeadClient& head, const VisionSessionOptions& options) {
  const RobotConfig robot;  // the simulated PUMA at INIT
  const HeadGeometry& geometry = robot.head().geometry();
  VisionSessionReport report{};
  report.location = robot.location();
  // A head that powered up somewhere: homed first (a session is the first thing a user runs).
  report.homed_ms = enable_and_home(head);

  // With an arm, the fixations are made from where it stands at the start of its path.
  Pose<Lab, Flange> flange = robot.flange_in_lab();
  JointAngles start_joints;
  if (options.arm != nullptr) {
    options.arm->set_tool(null_tool_location());
    options.arm->speed(options.arm_speed_percent);
    options.arm->wait_until_at_rest();
    report.location = options.arm->move_to(options.arm_path_start);
    start_joints = options.arm->where().joints;
    flange = t6_from_joints(PumaParameters::puma760(), start_joints) * flange_in_t6();
  }
  for (const Eigen::Vector3d& lab : options.targets_lab_mm) {
    const HeadAngles aim = fixate(geometry, flange.inverse() * Point<Lab>(lab));
    head.move_to(degrees_of(aim));
    const device::MoveResult r = head.wait_settled(0.05);
    FixationFigure f = measure(geometry, flange, lab, positions_of(r.final), options);
    f.target_deg = degrees_of(aim);
    f.settle_ms = r.settle_ms;
    report.fixations.push_back(f);
  }

  report.held_target_lab_mm = options.held_target_lab_mm;
  const Point<Lab> held(options.held_target_lab_mm);
  const device::FlangeMotion motion = options.sway.motion();
  const double hold_s = options.arm != nullptr ? options.arm_hold_seconds : options.sway_seconds;
  Pose<Lab, Flange> end = options.sway.at(options.sway_seconds).pose;
  for (bool feed_forward : {true, false}) {
    device::GazeHoldOptions hold;
    hold.stream_hz = options.stream_hz;
    hold.min_stream_hz = options.min_stream_hz;
    hold.feed_forward = feed_forward;
    GazeHoldFigure figure;
    figure.feed_forward = feed_forward;
    device::GazeHoldRun run;
    device::FlangeAtHostTime truth;  // where FLANGE was, on the head's clock
    FlangePath path;
    try {
      if (options.arm != nullptr) {
        ArmHold arm_hold = hold_on_arm(head, geometry, held, options, hold, start_joints);
        run = arm_hold.run;
        truth = arm_hold.truth;
        path = arm_hold.path;
      } else {
        head.start_recording();
        run = device::hold_gaze_run(head, geometry, held, motion, options.sway_seconds, hold);
        const double start_us = run.start_host_us;
        truth = [motion, start_us](double host_us) { return motion((host_us - start_us) * 1e-6); };
        path.source = "a synthetic sway";
      }
    } catch (const device::LinkBehind& e) {
      // The rest of the session still stands; this hold is reported as not measured.
      head.stop_recording();
      const double nan = std::numeric_limits<double>::quiet_NaN();
      figure.worst_left_px = figure.worst_right_px = figure.rms_left_px = figure.rms_right_px = nan;
      figure.telemetry_latency_median_ms = figure.telemetry_latency_worst_ms = nan;
      figure.frames = 0;
      figure.late_refused = e.refused();
      figure.not_measured = e.what();
      report.holds.push_back(figure);
      continue;
    }
    const auto samples = head.stop_recording();
    // gaze_error measures both eyes through one camera: the right eye's figures come from
    // a second pass through its own.
    device::GazeError e = device::gaze_error_following(samples, geometry, options.left_camera, held, truth,
                                                       run.start_host_us, hold_s);
    e.right_px = device::gaze_error_following(samples, geometry, options.right_camera, held, truth, run.start_host_us,
                                              hold_s)
                     .right_px;
    if (feed_forward) {
      // What the head was put to: the motion's extent and peaks, sampled each millisecond.
      describe(truth, run.start_host_us, hold_s, path, report);
      report.path = path;
    }
    end = truth(run.start_host_us + hold_s * 1e6).pose;
    if (e.left_px.empty()) throw device::DeviceTimeout("no telemetry arrived while the arm moved");
    std::vector<double> latency_ms;
    for (const auto& s : samples) latency_ms.push_back((s.received_host_us - s.host_time_us) * 1e-3);
    std::sort(latency_ms.begin(), latency_ms.end());
    figure.worst_left_px = e.worst_left_px();
    figure.worst_right_px = e.worst_right_px();
    figure.rms_left_px = e.rms_left_px();
    figure.rms_right_px = e.rms_right_px();
    figure.frames = static_cast<int>(e.left_px.size());
    figure.telemetry_latency_median_ms = latency_ms[latency_ms.size() / 2];
    figure.telemetry_latency_worst_ms = latency_ms.back();
    figure.stream_rate = run.rate;
    figure.late_refused = run.late_refused;
    report.holds.push_back(figure);
  }
  // Where the motion ended, at rest: the head holds the point; triangulate it from there.
  const HeadAngles aim = fixate(geometry, end.inverse() * held);
  head.move_to(degrees_of(aim));
  const device::MoveResult settled = head.wait_settled(0.05);
  report.after_hold = measure(geometry, end, options.held_target_lab_mm, positions_of(settled.final), options);
  report.after_hold.target_deg = degrees_of(aim);
  report.after_hold.settle_ms = settled.settle_ms;
  return report;
}

}  // namespace headkit::cli
