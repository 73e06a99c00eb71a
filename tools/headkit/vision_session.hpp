// SPDX-License-Identifier: MIT
// The main job: a vision-style session on a head (real, simulated or the QEMU image).
// 1. Fixate a sequence of LAB points from the robot's location: each saccade's settle
//    time and where the point then lands in each eye (px from the centre).
// 2. Hold fixation on a point while the PUMA moves FLANGE, with and without the
//    gaze-Jacobian rates streamed as feed-forward: worst and RMS pixel error in each eye.
//    Without an arm, a synthetic sway at up to 100 deg/s and 500 mm/s; with one (its VAL
//    driver in the options), a straight MOVES at VAL's top speed, the hold fed by WHERE's
//    time-stamped poses extrapolated to each target's instant, and measured against them
//    interpolated afterwards (arm/val_flange_feed.hpp).
// 3. Triangulate each fixated point back from where it lands in the two images (as a
//    sub-pixel detector reports it) and the angles the head reached; compare.
#pragma once

#include <string>
#include <vector>

#include "headkit/arm/val_arm.hpp"
#include "headkit/device/gaze_hold.hpp"
#include "headkit/robot_state.hpp"

namespace headkit::cli {

struct FixationFigure {
  Eigen::Vector3d target_lab_mm;
  device::AxisAngles_deg target_deg, reached_deg;
  double settle_ms, left_px, right_px;
  Eigen::Vector3d triangulated_lab_mm;
  double triangulation_error_mm, depth_sd_mm;
};

struct GazeHoldFigure {
  bool feed_forward;
  double worst_left_px, worst_right_px, rms_left_px, rms_right_px;
  int frames;
  // How long after its MCU stamp each telemetry frame reached the host (the link's
  // health: a figure taken over a link tens of ms behind is suspect), median and worst.
  double telemetry_latency_median_ms, telemetry_latency_worst_ms;
  // The rate targets were streamed at (hold_gaze adapts it to what the link delivers):
  // min, median and final. stream_rate.reduced: taken at times below the asked rate, so
  // not the asked rate's figure; late_refused: targets the firmware refused as late.
  device::StreamRateSummary stream_rate;
  uint32_t late_refused = 0;
  // Empty when measured; else why not (the link could not carry the targets in time even
  // at the least rate: LinkBehind's message), and the numbers above are NaN.
  std::string not_measured;
  bool measured() const { return not_measured.empty(); }
};

struct VisionSessionOptions {
  std::vector<Eigen::Vector3d> targets_lab_mm = default_targets();
  Eigen::Vector3d held_target_lab_mm{650, 1500, 975};
  device::SwayMotion sway = default_sway();
  double sway_seconds = 2.0;
  double stream_hz = 100;
  double min_stream_hz = 10;                 // the least hold_gaze slows to while the link falls behind
  double detector_resolution_px = 1.0 / 16;  // pixels are reported rounded to this
  // Each eye's camera: where points land and the pixel errors are measured through them,
  // distortion included (--camera-left / --camera-right); the report's by default.
  Intrinsics left_camera, right_camera;

  // The arm, when there is one: the hold runs on its motion from arm_path_start to
  // arm_path_end (TOOL = NULLTOOL), a straight line at arm_speed_percent of VAL's top
  // speed, for arm_hold_seconds from the MOVES; the fixations are made from arm_path_start.
  arm::ValArm* arm = nullptr;
  ValLocation arm_path_start = ValLocation::from_degrees({400, 190.13, 875, 80, -90, 0});
  ValLocation arm_path_end = ValLocation::from_degrees({900, 190.13, 1075, 100, -90, 0});
  double arm_speed_percent = 100;
  double arm_hold_seconds = 2.0;

  static std::vector<Eigen::Vector3d> default_targets();
  static device::SwayMotion default_sway();  // about INIT, 100 deg/s and 500 mm/s peaks
};

// Where FLANGE went while the gaze was held: its location (VAL's X Y Z O A T with TOOL =
// FLANGE) at the start and the end, and the box its origin stayed in (LAB).
struct FlangePath {
  std::string source;  // "a synthetic sway", or the arm's driver
  double seconds = 0;
  ValLocation start, end;
  Eigen::Vector3d min_lab_mm, max_lab_mm;
  double where_hz = 0, where_round_trip_ms = 0;  // with an arm: WHERE's rate and best round trip
  std::size_t where_dropped = 0;                 // WHEREs left out: their instant too uncertain
};

struct VisionSessionReport {
  ValLocation location;
  double homed_ms = 0;  // how long homing took, if the head had to be homed first (0: it was)
  std::vector<FixationFigure> fixations;
  Eigen::Vector3d held_target_lab_mm;
  double peak_flange_speed_mm_s, peak_flange_rate_dps;  // of the motion, sampled
  FlangePath path;                                      // of the first hold's motion
  std::vector<GazeHoldFigure> holds;                    // with, then without feed-forward
  FixationFigure after_hold;                            // the held point triangulated at the end of the sway
};

// Enables the head and, when it has not been homed (it powered up somewhere), homes it:
// the ms homing took, 0 when it was homed already.
double enable_and_home(device::HeadClient& head);

VisionSessionReport run_vision_session(device::HeadClient& head, const VisionSessionOptions& options = {});

}  // namespace headkit::cli
