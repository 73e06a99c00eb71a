// SPDX-License-Identifier: MIT
#include "headkit/vision/gaze_controller.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "headkit/aiming.hpp"
#include "headkit/angles.hpp"
#include "headkit/error.hpp"
#include "headkit/stereo.hpp"

namespace headkit::vision {
namespace {

// FLANGE dt_s on along a constant twist (both in LAB; the rotation about FLANGE's origin).
Pose<Lab, Flange> carried(const Pose<Lab, Flange>& flange, const FlangeTwist& twist, double dt_s) {
  const Eigen::Vector3d turn = twist.angular_rad_s * dt_s;
  const double angle = turn.norm();
  const Eigen::Matrix3d rotation = angle > 0 ? Eigen::AngleAxisd(angle, turn / angle).toRotationMatrix()
                                             : Eigen::Matrix3d::Identity();
  return Pose<Lab, Flange>(
      RigidTransform(rotation * flange.rotation(), flange.translation() + twist.linear_mm_s * dt_s));
}

}  // namespace

const char* delay_handling_name(DelayHandling d) { return d == DelayHandling::none ? "delay-free" : "predictor"; }

void GazeControllerOptions::validate() const {
  std::ostringstream why;
  if (!(lead_s >= 0 && lead_s <= 1)) why << "lead_s " << lead_s << " is not in [0, 1]";
  else if (!(saccade_threshold_deg > 0 && saccade_threshold_deg <= 90))
    why << "saccade_threshold_deg " << saccade_threshold_deg << " is not in (0, 90]";
  else if (!(alpha > 0 && alpha <= 1)) why << "alpha " << alpha << " is not in (0, 1]";
  else if (!(beta >= 0 && beta < 2)) why << "beta " << beta << " is not in [0, 2)";
  else if (!(initial_depth_mm > 0 && std::isfinite(initial_depth_mm)))
    why << "initial_depth_mm " << initial_depth_mm << " is not positive";
  else if (!(outlier_gate_mm > 0)) why << "outlier_gate_mm " << outlier_gate_mm << " is not positive";
  else if (outliers_to_reacquire < 1) why << "outliers_to_reacquire " << outliers_to_reacquire << " is under 1";
  else if (!(max_rate_deg_s > 0 && max_rate_deg_s <= 1000))
    why << "max_rate_deg_s " << max_rate_deg_s << " is not in (0, 1000]";
  else if (!(saccade_suppression_s >= 0 && saccade_suppression_s <= 2))
    why << "saccade_suppression_s " << saccade_suppression_s << " is not in [0, 2]";
  if (!why.str().empty()) throw InvalidArgument("gaze controller: " + why.str());
}

GazeController::GazeController(const HeadGeometry& geometry, const Intrinsics& left, const Intrinsics& right,
                               const GazeControllerOptions& options)
    : geometry_(geometry), left_(left), right_(right), options_(options), depth_mm_(options.initial_depth_mm) {
  options_.validate();
  left_.validate();
  right_.validate();
}

std::optional<Point<Lab>> GazeController::locate(const TargetSighting& s, const HeadAngles& head,
                                                 const Pose<Lab, Flange>& flange, bool& stereo,
                                                 double& stereo_range_mm) const {
  stereo = false;
  const auto left_eye = flange * cam_pos<Eye::left>(geometry_, head);
  const auto right_eye = flange * cam_pos<Eye::right>(geometry_, head);
  if (s.left_px && s.right_px) {
    const StereoRig rig(geometry_, head, left_, right_);
    StereoOptions o;
    o.covariance = false;
    const StereoPoint p = rig.triangulate(StereoMethod::midpoint, *s.left_px, *s.right_px, o);
    const Point<Lab> lab = flange * p.point;
    const double range_mm = (lab - left_eye.origin()).norm();
    // In front of both eyes and not absurdly far (nearly parallel rays): a stereo point.
    if (p.ok() && (left_eye.inverse() * lab).z() > 0 && (right_eye.inverse() * lab).z() > 0 && range_mm < 50000) {
      stereo = true;
      stereo_range_mm = range_mm;
      return lab;
    }
  }
  // One eye: along its ray, at the last stereo depth.
  Pixel ideal;
  if (s.left_px && left_.try_undistort(*s.left_px, ideal)) {
    const Ray<Lab> ray = back_project(left_, left_eye, *s.left_px);
    return ray.origin + ray.direction.vector() * depth_mm_;
  }
  if (s.right_px && right_.try_undistort(*s.right_px, ideal)) {
    const Ray<Lab> ray = back_project(right_, right_eye, *s.right_px);
    return ray.origin + ray.direction.vector() * depth_mm_;
  }
  return std::nullopt;
}

std::optional<GazeCommand> GazeController::on_sighting(const TargetSighting& sighting, double now_host_us,
                                                       const HeadAngles& head_now, const Pose<Lab, Flange>& flange_now,
                                                       const FlangeTwist& flange_twist_now) {
  // The predictor places the sighting with the head as it was at the exposure, at the
  // exposure's instant; the delay-free controller takes the image for now.
  const bool predict = options_.delay == DelayHandling::predictor;
  const HeadAngles& head = predict ? sighting.head_at_exposure : head_now;
  const Pose<Lab, Flange>& flange = predict ? sighting.flange_at_exposure : flange_now;
  const double measured_us = predict ? sighting.exposure_host_us : now_host_us;
  bool stereo = false;
  double stereo_range_mm = 0;
  std::optional<Point<Lab>> seen;
  try {
    seen = locate(sighting, head, flange, stereo, stereo_range_mm);
  } catch (const Error&) {
    seen.reset();  // a ray the lens model cannot give: as unseen
  }
  if (!seen) return std::nullopt;

  // The alpha-beta tracker, at the sighting's instant; an outlier is left out unless the
  // target has plainly moved (several in a row).
  const double dt_s = (measured_us - estimate_us_) / 1e6;
  bool left_out = false;
  // A frame exposed no later than one already taken (repeated, or out of order) is nothing
  // new: not a second outlier that agrees with the first, nor a reason to saccade.
  const bool repeated = tracking_ && !(sighting.exposure_host_us > last_exposure_us_ + 100);
  last_exposure_us_ = std::max(last_exposure_us_, sighting.exposure_host_us);
  if (!tracking_ || dt_s > 1.0) {  // first sight, or lost for long: start again from it
    position_mm_ = seen->vector();
    velocity_mm_s_.setZero();
    estimate_us_ = measured_us;
    outliers_in_a_row_ = 0;
  } else if (repeated || !(dt_s > 1e-4)) {
    left_out = true;  // nothing new: the frame it repeats had its say
  } else {
    const Eigen::Vector3d predicted = position_mm_ + velocity_mm_s_ * dt_s;
    const Eigen::Vector3d residual = seen->vector() - predicted;
    const bool outlier = residual.norm() > options_.outlier_gate_mm;
    if (outlier) {
      // Outliers count towards a re-acquisition only while they agree with one another.
      const bool agrees = outliers_in_a_row_ > 0 &&
                          (seen->vector() - last_outlier_mm_).norm() <= options_.outlier_gate_mm;
      outliers_in_a_row_ = agrees ? outliers_in_a_row_ + 1 : 1;
      last_outlier_mm_ = seen->vector();
    }
    if (outlier && outliers_in_a_row_ < options_.outliers_to_reacquire) {
      left_out = true;  // the estimate stays where it was, and is carried forward below
    } else if (outlier) {
      position_mm_ = seen->vector();  // somewhere new: start again from it
      velocity_mm_s_.setZero();
      estimate_us_ = measured_us;
      outliers_in_a_row_ = 0;
    } else {
      position_mm_ = predicted + options_.alpha * residual;
      velocity_mm_s_ += options_.beta * residual / dt_s;
      estimate_us_ = measured_us;
      outliers_in_a_row_ = 0;
    }
  }
  tracking_ = true;
  if (stereo && !left_out) depth_mm_ = stereo_range_mm;  // an outlier's depth steers nothing either

  GazeCommand command;
  command.at_host_us = now_host_us + 1e6 * options_.lead_s;
  command.target_lab = Point<Lab>(position_mm_ + velocity_mm_s_ * (command.at_host_us - estimate_us_) / 1e6);
  command.target_velocity_mm_s = velocity_mm_s_;
  command.stereo = stereo;
  try {
    // Where FLANGE will be at the command's instant, and how it then moves (vestibular).
    const FlangeTwist twist = options_.vestibular ? flange_twist_now : FlangeTwist{};
    const Pose<Lab, Flange> flange_then = carried(flange_now, twist, options_.lead_s);
    const Point<Flange> in_flange = flange_then.inverse() * command.target_lab;
    command.angles = fixate(geometry_, in_flange);
    // d(target in FLANGE)/dt: the target's own motion, and FLANGE's (the gaze Jacobian).
    const Eigen::Vector3d target_rate_in_flange = flange_then.rotation().transpose() * velocity_mm_s_ +
                                                  flange_point_velocity_jacobian(flange_then, command.target_lab) *
                                                      twist.stacked();
    const Eigen::Vector3d rates = fixation_jacobian(geometry_, in_flange) * target_rate_in_flange;
    const double cap = deg_to_rad(options_.max_rate_deg_s);
    command.rates = {std::clamp(rates.x(), -cap, cap), std::clamp(rates.y(), -cap, cap),
                     std::clamp(rates.z(), -cap, cap)};
  } catch (const Error&) {
    return std::nullopt;  // a point the head cannot fixate
  }
  const bool finite = std::isfinite(command.angles.alt_rad) && std::isfinite(command.angles.az_left_rad) &&
                      std::isfinite(command.angles.az_right_rad) && std::isfinite(command.rates.alt_rad_s) &&
                      std::isfinite(command.rates.az_left_rad_s) && std::isfinite(command.rates.az_right_rad_s) &&
                      command.target_lab.vector().allFinite();
  if (!finite) return std::nullopt;
  const Eigen::Vector3d mid = (flange_now * cam_pos<Eye::left>(geometry_, head_now)).origin().vector() * 0.5 +
                              (flange_now * cam_pos<Eye::right>(geometry_, head_now)).origin().vector() * 0.5;
  command.depth_mm = (command.target_lab.vector() - mid).norm();
  // A saccade when the target is far out on a retina (by the image itself, not by the
  // head's latest angles, which a stalled link can leave behind), or off one retina.
  const double threshold = deg_to_rad(options_.saccade_threshold_deg);
  const auto off_axis_rad = [](const Intrinsics& camera, const std::optional<Pixel>& px) {
    Pixel ideal;
    if (!px || !camera.try_undistort(*px, ideal)) return kPi;
    const Eigen::Vector2d c = camera.centred(ideal);
    return std::hypot(camera.angle_of_x_offset(c.x()), camera.angle_of_y_offset(c.y()));
  };
  const bool far = off_axis_rad(left_, sighting.left_px) > threshold ||
                   off_axis_rad(right_, sighting.right_px) > threshold;
  const bool suppressed = sighting.exposure_host_us < suppress_saccades_until_us_ || left_out;
  command.kind = far && !suppressed ? GazeCommand::Kind::saccade : GazeCommand::Kind::pursuit;
  if (command.kind == GazeCommand::Kind::saccade) {
    suppress_saccades_until_us_ = now_host_us + 1e6 * options_.saccade_suppression_s;
  }
  return command;
}

}  // namespace headkit::vision
