// SPDX-License-Identifier: MIT
#include "headkit/arm/orbit.hpp"

#include <cmath>
#include <string>

#include "headkit/angles.hpp"
#include "headkit/error.hpp"

namespace headkit::arm {
namespace {

RigidTransform turn_about_vertical_through(const Eigen::Vector3d& point, double turn_rad) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(turn_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return RigidTransform(r, point - r * point);
}

}  // namespace

Pose<Lab, Flange> OrbitPlan::flange_at(double fraction) const {
  return Pose<Lab, Flange>(turn_about_vertical_through(point.vector(), fraction * turn_rad) * start_flange.transform());
}

OrbitPlan plan_orbit(const Point<Lab>& point, double radius_mm, double turn_rad, const Pose<Lab, Flange>& flange_now) {
  if (!point.vector().allFinite()) throw InvalidArgument("orbit: the point is not finite");
  if (!(std::isfinite(radius_mm) && radius_mm > 0)) {
    throw InvalidArgument("orbit: the radius must be positive, got " + std::to_string(radius_mm) + " mm");
  }
  // Exactly half a turn names no way round: MOVES's one rotation axis would be either.
  if (!(std::isfinite(turn_rad) && std::abs(turn_rad) < kPi)) {
    throw InvalidArgument("orbit: the turn must be under 180 deg either way, got " +
                          std::to_string(rad_to_deg(turn_rad)) + " deg");
  }
  Eigen::Vector3d side = flange_now.translation() - point.vector();
  side.z() = 0;
  if (side.norm() < 1e-6) {
    throw InvalidArgument("orbit: FLANGE is directly above or below the point: no side to orbit from");
  }
  side.normalize();
  OrbitPlan p;
  p.point = point;
  p.radius_mm = radius_mm;
  p.turn_rad = turn_rad;
  // Facing the point: Z towards it, Y down, X = Y x Z (right-handed).
  const Eigen::Vector3d z = -side, y = -Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d r;
  r.col(0) = y.cross(z);
  r.col(1) = y;
  r.col(2) = z;
  p.start_flange = Pose<Lab, Flange>(RigidTransform(r, point.vector() + radius_mm * side));
  // TOOL: FLANGE pushed out along its Z to the point.
  const RigidTransform flange_to_point = RigidTransform::translate(0, 0, radius_mm);
  p.remote_tool = Pose<T6, Tool>(flange_in_t6().transform() * flange_to_point);
  const Pose<Lab, T6> t6(p.start_flange.transform() * flange_in_t6().transform().inverse());
  p.start_with_null_tool = location_of(Pose<Lab, Tool>(t6.transform() * null_tool().transform()));
  const RigidTransform tool_start = t6.transform() * p.remote_tool.transform();
  p.start = location_of(Pose<Lab, Tool>(tool_start));
  p.goal = location_of(Pose<Lab, Tool>(turn_about_vertical_through(point.vector(), turn_rad) * tool_start));
  return p;
}

}  // namespace headkit::arm
