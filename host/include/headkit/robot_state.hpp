// SPDX-License-Identifier: MIT
// The report's section 15 state structures in modern form: Camera, HeadConfig and
// RobotConfig, whose update functions (Head_Move, Rob_Move, Rob_Set_Tool) recompute and
// cache the partial products of the LAB -> CamPos chain, so reading a frame is free.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <ostream>

#include "headkit/camera.hpp"
#include "headkit/head_geometry.hpp"
#include "headkit/puma.hpp"
#include "headkit/stereo.hpp"
#include "headkit/val_location.hpp"

namespace headkit {

using Timestamp = std::chrono::system_clock::time_point;

// Intrinsic camera state (the report's Camera).
struct Camera {
  Intrinsics intrinsics;
  double focus_distance_mm = report::kStandardFocusDistance_mm;
  double f_stop = 0;  // 0: not known
  Timestamp modified = std::chrono::system_clock::now();

  Eigen::Matrix4d lens() const { return intrinsics.c_matrix(); }  // Ca_Lens
  Eigen::Vector2d phys_to_pixel() const { return {intrinsics.centre_x_px, intrinsics.centre_y_px}; }
};

// Head geometry and pose (the report's Head_Config), with CamAxis, CamPos and CamPos^-1
// of each eye cached.
class HeadConfig {
 public:
  explicit HeadConfig(const HeadGeometry& geometry = {}, const Camera& left = {}, const Camera& right = {});

  // Head_Move: set the angles and recompute both eyes' frames.
  void move(const HeadAngles& angles);

  const HeadGeometry& geometry() const { return geometry_; }
  const HeadAngles& angles() const { return angles_; }
  const Camera& camera(Eye eye) const { return eye == Eye::left ? left_camera_ : right_camera_; }
  Camera& camera(Eye eye) { return eye == Eye::left ? left_camera_ : right_camera_; }
  Timestamp modified() const { return modified_; }

  template <Eye E>
  const Pose<Flange, frame::CamAxis<E>>& cam_axis() const {
    if constexpr (E == Eye::left) return cam_axis_left_;
    else return cam_axis_right_;
  }
  template <Eye E>
  const Pose<Flange, frame::CamPos<E>>& cam_pos() const {
    if constexpr (E == Eye::left) return cam_pos_left_;
    else return cam_pos_right_;
  }
  template <Eye E>
  const Pose<frame::CamPos<E>, Flange>& cam_pos_inverse() const {
    if constexpr (E == Eye::left) return cam_pos_left_inv_;
    else return cam_pos_right_inv_;
  }

  StereoRig stereo_rig() const {
    return StereoRig(geometry_, angles_, left_camera_.intrinsics, right_camera_.intrinsics);
  }

 private:
  HeadGeometry geometry_;
  Camera left_camera_, right_camera_;
  HeadAngles angles_;
  Timestamp modified_;
  Pose<Flange, CamAxisL> cam_axis_left_;
  Pose<Flange, CamAxisR> cam_axis_right_;
  Pose<Flange, CamL> cam_pos_left_;
  Pose<Flange, CamR> cam_pos_right_;
  Pose<CamL, Flange> cam_pos_left_inv_;
  Pose<CamR, Flange> cam_pos_right_inv_;
};

// Whether RobotConfig drives a real arm or only tracks a simulated one (Rob_man_sim).
enum class RobotMode : std::uint8_t { device, simulated };

// The link to a real arm (for the lab's PUMA, its VAL controller). headkit does not ship
// one; a program that drives an arm implements this and attaches it.
class ArmDriver {
 public:
  virtual ~ArmDriver() = default;
  // Each returns the TOOL location the arm reports after the move.
  virtual ValLocation move_to(const ValLocation& tool_location) = 0;
  virtual ValLocation move_joints(const JointAngles& joints) = 0;
  virtual void set_tool(const ValLocation& relative_tool) = 0;
};

// The arm and head (the report's Rob_Config).
class RobotConfig {
 public:
  explicit RobotConfig(RobotMode mode = RobotMode::simulated, const PumaParameters& arm = PumaParameters::puma760(),
                       const HeadConfig& head = HeadConfig());

  void attach_driver(std::shared_ptr<ArmDriver> driver) { driver_ = std::move(driver); }
  RobotMode mode() const { return mode_; }

  // Rob_Move: move TOOL to a location (in device mode the arm moves first and its
  // reported location is used), then recompute the cached frames.
  void move_to(const ValLocation& tool_location);
  // The same from joint angles (forward kinematics when simulated).
  void move_joints(const JointAngles& joints);
  // Rob_Set_Tool: redefine TOOL as a relative location w.r.t. T6; the arm does not move,
  // so T6 and FLANGE stay and the TOOL location changes.
  void set_tool(const ValLocation& relative_tool);
  // Head_Move through the robot, for symmetry with the report's calls.
  void move_head(const HeadAngles& angles) { head_.move(angles); }

  const ValLocation& location() const { return location_; }             // Rob_Location
  const ValLocation& tool_location() const { return tool_; }            // Rob_Tool
  const std::optional<JointAngles>& joints() const { return joints_; }  // known after move_joints
  const PumaParameters& arm() const { return arm_; }
  const HeadConfig& head() const { return head_; }
  HeadConfig& head() { return head_; }
  Timestamp modified() const { return modified_; }

  const Pose<Lab, Tool>& tool_in_lab() const { return tool_in_lab_; }           // T7
  const Pose<T6, Tool>& tool_in_t6() const { return tool_in_t6_; }              // A7
  const Pose<Lab, T6>& t6_in_lab() const { return t6_in_lab_; }                 // T6
  const Pose<Tool, Flange>& flange_in_tool() const { return flange_in_tool_; }  // A8
  const Pose<Lab, Flange>& flange_in_lab() const { return flange_in_lab_; }     // Rob_FLANGE (T8)
  const Pose<Flange, Lab>& lab_in_flange() const { return lab_in_flange_; }     // Rob_Fl_Inv

  // T14: a camera in LAB, and LAB points in a camera (what the imaging model needs).
  template <Eye E>
  Pose<Lab, frame::CamPos<E>> camera_in_lab() const {
    return flange_in_lab_ * head_.cam_pos<E>();
  }

 private:
  ArmDriver& driver();
  void recompute_from_tool_location();

  RobotMode mode_;
  PumaParameters arm_;
  HeadConfig head_;
  std::shared_ptr<ArmDriver> driver_;
  Timestamp modified_;
  ValLocation location_;
  ValLocation tool_;
  std::optional<JointAngles> joints_;
  Pose<Lab, Tool> tool_in_lab_;
  Pose<T6, Tool> tool_in_t6_;
  Pose<Lab, T6> t6_in_lab_;
  Pose<Tool, Flange> flange_in_tool_;
  Pose<Lab, Flange> flange_in_lab_;
  Pose<Flange, Lab> lab_in_flange_;
};

std::ostream& operator<<(std::ostream& os, const Camera& camera);      // Cam_Dump
std::ostream& operator<<(std::ostream& os, const HeadConfig& head);    // Head_Dump
std::ostream& operator<<(std::ostream& os, const RobotConfig& robot);  // Rob_Dump

}  // namespace headkit
