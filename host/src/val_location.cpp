// SPDX-License-Identifier: MIT
#include "headkit/val_location.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "headkit/angles.hpp"
#include "headkit/error.hpp"
#include "headkit/shared/report_constants.hpp"

namespace headkit {
namespace {

// Rz(-90) Ry(90): the orientation of T6 at JntAng = 0 (X along LAB -Z, Y along LAB X,
// Z along LAB -Y). Exact entries rather than cos(pi/2), which is 6e-17, not 0.
Eigen::Matrix3d t6_zero_orientation() {
  Eigen::Matrix3d r;
  r << 0, 1, 0, 0, 0, -1, -1, 0, 0;
  return r;
}

Eigen::Matrix3d relative_rotation(double o_rad, double a_rad, double t_rad) {
  return (RigidTransform::rot_x(-o_rad) * RigidTransform::rot_y(a_rad) * RigidTransform::rot_z(t_rad)).rotation();
}

void require_finite(const ValLocation& loc, const char* what) {
  const auto v = loc.to_degrees();
  for (double x : v) {
    if (!std::isfinite(x)) throw InvalidArgument(std::string(what) + " has a non-finite component");
  }
}

// Inverse of R = Rz(phi) Ry(theta) Rz(psi) with theta in [0, pi]. psi comes from the
// third row, then phi from R Rz(-psi)'s middle column, (-sin phi, cos phi, 0) for every
// theta: this keeps R's recomposition exact even where psi is poorly conditioned, and in
// gimbal lock (theta = 0 or pi) it gives phi with psi = 0.
struct ZyzAngles {
  double phi, theta, psi;
};
ZyzAngles zyz_from_rotation(const Eigen::Matrix3d& r) {
  const double sin_theta = std::hypot(r(0, 2), r(1, 2));
  ZyzAngles out{};
  out.theta = std::atan2(sin_theta, r(2, 2));
  constexpr double kGimbalLockSinTheta = 1e-12;
  out.psi = sin_theta < kGimbalLockSinTheta ? 0.0 : std::atan2(r(2, 1), -r(2, 0));
  const double s = std::sin(out.psi), c = std::cos(out.psi);
  out.phi = std::atan2(-(s * r(0, 0) + c * r(0, 1)), s * r(1, 0) + c * r(1, 1));
  return out;
}

// (O, A, T) of the absolute form's rotation R = Rz(O-90) Ry(A+90) Rz(T).
ValLocation location_from_absolute(const Eigen::Matrix3d& r, const Eigen::Vector3d& origin_mm) {
  const ZyzAngles zyz = zyz_from_rotation(r);
  ValLocation loc;
  loc.x_mm = origin_mm.x();
  loc.y_mm = origin_mm.y();
  loc.z_mm = origin_mm.z();
  loc.o_rad = wrap_to_pi(zyz.phi + kPi / 2);
  loc.a_rad = zyz.theta - kPi / 2;
  loc.t_rad = wrap_to_pi(zyz.psi);
  return loc;
}

}  // namespace

ValLocation ValLocation::from_degrees(double x_mm, double y_mm, double z_mm, double o_deg, double a_deg, double t_deg) {
  return {x_mm, y_mm, z_mm, deg_to_rad(o_deg), deg_to_rad(a_deg), deg_to_rad(t_deg)};
}

ValLocation ValLocation::from_degrees(const std::array<double, 6>& v) {
  return from_degrees(v[0], v[1], v[2], v[3], v[4], v[5]);
}

std::array<double, 6> ValLocation::to_degrees() const {
  return {x_mm, y_mm, z_mm, rad_to_deg(o_rad), rad_to_deg(a_rad), rad_to_deg(t_rad)};
}

ValLocation init_location() {
  using namespace report;
  return ValLocation::from_degrees(kInitX_mm, kInitY_mm, kInitZ_mm, kInitO_deg, kInitA_deg, kInitT_deg);
}

Pose<Lab, Tool> tool_in_lab(const ValLocation& loc) {
  require_finite(loc, "the location");
  const Eigen::Matrix3d r = t6_zero_orientation() * relative_rotation(loc.o_rad, loc.a_rad, loc.t_rad);
  return Pose<Lab, Tool>(RigidTransform(r, Eigen::Vector3d(loc.x_mm, loc.y_mm, loc.z_mm)));
}

ValLocation location_of(const Pose<Lab, Tool>& tool) {
  return location_from_absolute(tool.rotation(), tool.translation());
}

Pose<T6, Tool> tool_transform(const ValLocation& rel) {
  require_finite(rel, "the tool location");
  return Pose<T6, Tool>(RigidTransform(relative_rotation(rel.o_rad, rel.a_rad, rel.t_rad),
                                       Eigen::Vector3d(rel.x_mm, rel.y_mm, rel.z_mm)));
}

ValLocation relative_location_of(const Pose<T6, Tool>& tool) {
  // Rx(-O) Ry(A) Rz(T) = R0^-1 * (absolute rotation), so the absolute inverse serves.
  return location_from_absolute(t6_zero_orientation() * tool.rotation(), tool.translation());
}

ValLocation null_tool_location() {
  const auto& oat = report::kNullToolOAT_deg;
  return ValLocation::from_degrees(0, 0, 0, oat[0], oat[1], oat[2]);
}

Pose<T6, Tool> null_tool() {
  // Exactly R0^-1 (= R0^T), which is what (90, -90, 0) means; built from the exact
  // matrix so that T6 * NULLTOOL is exactly LAB-aligned at JntAng = 0.
  return Pose<T6, Tool>(RigidTransform(t6_zero_orientation().transpose(), Eigen::Vector3d::Zero()));
}

ValLocation flange_tool_location() {
  const auto& oat = report::kFlangeToolOAT_deg;
  return ValLocation::from_degrees(0, 0, 0, oat[0], oat[1], oat[2]);
}

Pose<T6, Flange> flange_in_t6() {
  // Rx(180) Rz(-90) with exact entries: X_F = Y_T6, Y_F = X_T6, Z_F = -Z_T6.
  Eigen::Matrix3d r;
  r << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return Pose<T6, Flange>(RigidTransform(r, Eigen::Vector3d::Zero()));
}

Pose<Tool, Flange> flange_in_tool(const Pose<T6, Tool>& tool) { return tool.inverse() * flange_in_t6(); }

Pose<Lab, T6> t6_in_lab(const Pose<Lab, Tool>& tool, const Pose<T6, Tool>& tool_in_t6) {
  return tool * tool_in_t6.inverse();
}

Pose<Lab, Flange> flange_in_lab(const ValLocation& tool_location, const Pose<T6, Tool>& tool_in_t6) {
  return tool_in_lab(tool_location) * flange_in_tool(tool_in_t6);
}

std::ostream& operator<<(std::ostream& os, const ValLocation& loc) {
  const auto v = loc.to_degrees();
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << "X " << v[0] << "  Y " << v[1] << "  Z " << v[2] << " mm   O " << v[3]
    << "  A " << v[4] << "  T " << v[5] << " deg";
  return os << s.str();
}

}  // namespace headkit
