// SPDX-License-Identifier: MIT
#include "headkit/robot_state.hpp"

#include <cmath>

#include "headkit/error.hpp"

namespace headkit {

HeadConfig::HeadConfig(const HeadGeometry& geometry, const Camera& left, const Camera& right)
    : geometry_(geometry), left_camera_(left), right_camera_(right) {
  geometry_.validate();
  left_camera_.intrinsics.validate();
  right_camera_.intrinsics.validate();
  cam_axis_left_ = headkit::cam_axis<Eye::left>(geometry_);
  cam_axis_right_ = headkit::cam_axis<Eye::right>(geometry_);
  move(HeadAngles{});
}

void HeadConfig::move(const HeadAngles& a) {
  if (!std::isfinite(a.alt_rad) || !std::isfinite(a.az_left_rad) || !std::isfinite(a.az_right_rad)) {
    throw InvalidArgument("head angles must be finite");
  }
  angles_ = a;
  cam_pos_left_ = headkit::cam_pos<Eye::left>(geometry_, a);
  cam_pos_right_ = headkit::cam_pos<Eye::right>(geometry_, a);
  cam_pos_left_inv_ = cam_pos_left_.inverse();
  cam_pos_right_inv_ = cam_pos_right_.inverse();
  modified_ = std::chrono::system_clock::now();
}

RobotConfig::RobotConfig(RobotMode mode, const PumaParameters& arm, const HeadConfig& head)
    : mode_(mode), arm_(arm), head_(head), location_(init_location()), tool_(null_tool_location()) {
  tool_in_t6_ = null_tool();
  recompute_from_tool_location();
}

ArmDriver& RobotConfig::driver() {
  if (!driver_) throw Error("the robot is in device mode but no arm driver is attached");
  return *driver_;
}

void RobotConfig::recompute_from_tool_location() {
  tool_in_lab_ = headkit::tool_in_lab(location_);
  t6_in_lab_ = headkit::t6_in_lab(tool_in_lab_, tool_in_t6_);
  flange_in_tool_ = headkit::flange_in_tool(tool_in_t6_);
  flange_in_lab_ = tool_in_lab_ * flange_in_tool_;
  lab_in_flange_ = flange_in_lab_.inverse();
  modified_ = std::chrono::system_clock::now();
}

void RobotConfig::move_to(const ValLocation& target) {
  headkit::tool_in_lab(target);  // validates before anything moves
  location_ = mode_ == RobotMode::device ? driver().move_to(target) : target;
  joints_.reset();
  recompute_from_tool_location();
}

void RobotConfig::move_joints(const JointAngles& joints) {
  const ValLocation simulated = location_from_joints(arm_, joints, tool_in_t6_);  // validates too
  location_ = mode_ == RobotMode::device ? driver().move_joints(joints) : simulated;
  joints_ = joints;
  recompute_from_tool_location();
}

void RobotConfig::set_tool(const ValLocation& relative_tool) {
  const Pose<T6, Tool> new_tool = tool_transform(relative_tool);  // validates
  if (mode_ == RobotMode::device) driver().set_tool(relative_tool);
  tool_ = relative_tool;
  tool_in_t6_ = new_tool;
  // The arm did not move: T6 stays, TOOL is re-derived from it.
  location_ = location_of(t6_in_lab_ * tool_in_t6_);
  recompute_from_tool_location();
}

std::ostream& operator<<(std::ostream& os, const Camera& c) {
  return os << "camera: " << c.intrinsics << "  focus " << c.focus_distance_mm << " mm  f/" << c.f_stop;
}

std::ostream& operator<<(std::ostream& os, const HeadConfig& h) {
  os << "head: " << h.angles() << "\n  geometry: " << h.geometry() << "\n  left " << h.camera(Eye::left) << "\n  right "
     << h.camera(Eye::right) << "\n";
  return os << h.cam_pos<Eye::left>() << "\n" << h.cam_pos<Eye::right>() << "\n";
}

std::ostream& operator<<(std::ostream& os, const RobotConfig& r) {
  os << "robot (" << (r.mode() == RobotMode::device ? "device" : "simulated") << ")\n  location: " << r.location()
     << "\n  tool:     " << r.tool_location() << "\n";
  if (r.joints()) os << "  joints:   " << *r.joints() << "\n";
  return os << r.flange_in_lab() << "\n" << r.head();
}

}  // namespace headkit
