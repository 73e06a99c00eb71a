// SPDX-License-Identifier: MIT
// The gaze behaviours driven by what the cameras see (docs/vision.md, "Behaviours"): from
// each frame pair's sighting of the target, where the target is in LAB (stereo when both
// eyes see it, along one eye's ray at the last depth when only one does), tracked over
// time by an alpha-beta filter; then the command that puts both eyes on it: a saccade
// when the eyes are far off, else a pursuit target with its rates (the firmware follows
// the rates between frames). Vergence is part of every command: both azimuths fixate the
// tracked point, so they converge at its depth.
//
// Delays. A frame shows the world as it was at its exposure, 50-100 ms before the program
// has it. A delay-free controller (DelayHandling::none) reads the image as if it showed
// now: the eyes' motion since the exposure is counted again in the error, and past a
// delay of a frame or so the loop oscillates and grows. The predictor
// (DelayHandling::predictor) is Brown's multi-delay Smith predictor in the form this head
// allows: the head's own state at the exposure is known (its telemetry, on the same
// clock), so the sighting is placed with the head as it was, and the target estimate is
// carried forward from the exposure to the command's instant along its velocity. Each
// input keeps its own delay: the image its visual delay, the head its telemetry's.
//
// The vestibulo-ocular behaviour. When FLANGE moves (the arm, or a sway), the target
// moves across the eyes although it stands still in LAB. The controller is given
// FLANGE's twist now (the head's "vestibular" sense: the arm's own motion, with no visual
// delay) and, with `vestibular` on, (1) fixates the target from where FLANGE will be at
// the command's instant (now + lead_s along the twist), and (2) adds to the pursuit rates
// the gaze Jacobian's counter-rotation for that twist (gaze_jacobian.hpp): the eyes turn
// against the head's motion before any image shows it. Vision then corrects only what the
// twist did not foresee.
//
// Pure: no I/O, no clock; one call per frame pair, from one thread.
#pragma once

#include <optional>

#include "headkit/camera.hpp"
#include "headkit/gaze_jacobian.hpp"
#include "headkit/head_geometry.hpp"
#include "headkit/pose.hpp"

namespace headkit::vision {

enum class DelayHandling { none, predictor };
const char* delay_handling_name(DelayHandling d);

// One frame pair's view of the target, with the state at its exposure.
struct TargetSighting {
  double exposure_host_us = 0;
  HeadAngles head_at_exposure;
  Pose<Lab, Flange> flange_at_exposure;
  std::optional<Pixel> left_px, right_px;  // where each eye sees it (measured pixels)
};

struct GazeControllerOptions {
  DelayHandling delay = DelayHandling::predictor;
  // A pursuit target is set for this long after now: the link's and the loop's own lag.
  double lead_s = 0.010;
  // A target imaged further than this from an eye's centre, or not seen by one eye, is
  // gone to by a saccade, not by pursuit.
  double saccade_threshold_deg = 3.0;
  // The alpha-beta tracker's gains (per sighting): position and velocity.
  double alpha = 0.5;
  double beta = 0.15;
  // The target's distance from the eyes when only one eye has seen it yet.
  double initial_depth_mm = 1500;
  // A sighting further than this from the tracker's prediction is an outlier (a wrong
  // stereo match, another bright thing) and left out: it steers nothing and triggers no
  // saccade. This many in a row, each within the gate of the one before, is the target
  // somewhere new (it jumped): the tracker starts again from it, and the eyes saccade
  // there. Each one more costs a saccade a frame of latency.
  double outlier_gate_mm = 250;
  int outliers_to_reacquire = 2;
  // The commanded rates are capped at this, per axis: a tracker upset can ask no more.
  double max_rate_deg_s = 200;
  // Saccadic suppression: for this long after a saccade is commanded, the frames still
  // in flight (exposed before the eyes landed) show the target off-centre and would
  // trigger it again; they steer pursuit only.
  double saccade_suppression_s = 0.15;
  // The vestibulo-ocular feed-forward from FLANGE's twist (above). Off: vision alone
  // corrects the head's own motion, a visual delay late.
  bool vestibular = true;

  // InvalidArgument naming the first value out of range.
  void validate() const;
};

struct GazeCommand {
  enum class Kind { saccade, pursuit };
  Kind kind = Kind::pursuit;
  HeadAngles angles;  // where the eyes should be at at_host_us
  HeadRates rates;    // and how fast they then turn (pursuit)
  double at_host_us = 0;
  Point<Lab> target_lab;  // the target estimate the command fixates (at at_host_us)
  Eigen::Vector3d target_velocity_mm_s = Eigen::Vector3d::Zero();  // LAB
  double depth_mm = 0;  // the target's distance from the eyes' midpoint: vergence's depth
  bool stereo = false;  // this sighting placed the target by both eyes
};

class GazeController {
 public:
  // InvalidArgument from the options or a camera model.
  GazeController(const HeadGeometry& geometry, const Intrinsics& left, const Intrinsics& right,
                 const GazeControllerOptions& options = {});

  // The command for this sighting, given the head's and FLANGE's state now (the latest
  // telemetry, FLANGE's pose and twist: origin velocity and angular velocity, in LAB). nullopt when neither eye sees
  // the target (the caller holds, or searches), or the target cannot be fixated (behind the head, inside the altitude
  // circle), or any value came out not finite: nothing throws.
  std::optional<GazeCommand> on_sighting(const TargetSighting& sighting, double now_host_us, const HeadAngles& head_now,
                                         const Pose<Lab, Flange>& flange_now, const FlangeTwist& flange_twist_now);
  void reset() { tracking_ = false; }
  const GazeControllerOptions& options() const { return options_; }

 private:
  // The sighting in LAB; `stereo` and its range from the left eye when both eyes placed it
  // (kept as the one-eye depth only once the tracker accepts the sighting).
  std::optional<Point<Lab>> locate(const TargetSighting& s, const HeadAngles& head, const Pose<Lab, Flange>& flange,
                                   bool& stereo, double& stereo_range_mm) const;

  HeadGeometry geometry_;
  Intrinsics left_, right_;
  GazeControllerOptions options_;
  bool tracking_ = false;
  int outliers_in_a_row_ = 0;
  Eigen::Vector3d last_outlier_mm_ = Eigen::Vector3d::Zero();
  double suppress_saccades_until_us_ = -1e300;
  Eigen::Vector3d position_mm_ = Eigen::Vector3d::Zero(), velocity_mm_s_ = Eigen::Vector3d::Zero();
  double estimate_us_ = 0;            // the instant position_mm_ is for
  double last_exposure_us_ = -1e300;  // the latest sighting's exposure: a repeat is nothing new
  double depth_mm_;                   // the last stereo depth along the eye's ray
};

}  // namespace headkit::vision
