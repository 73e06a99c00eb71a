// SPDX-License-Identifier: MIT
#include "headkit/rigid.hpp"

#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "headkit/error.hpp"

namespace headkit {
namespace {
constexpr double kHalfPi = 1.57079632679489661923;
}
}  // namespace headkit

namespace headkit {

namespace {
// cos and sin, exact at whole quarter turns: cos(pi/2) is 6e-17 in floating point, and
// the report's frames are full of 90-degree rotations whose zeros should stay zeros.
struct CosSin {
  double c, s;
};
CosSin cos_sin(double rad) {
  const double quarter_turns = std::nearbyint(rad / (kHalfPi));
  if (std::abs(rad - quarter_turns * kHalfPi) <= 4e-16 * std::max(1.0, std::abs(rad))) {
    switch (static_cast<long long>(quarter_turns) & 3) {
      case 0: return {1, 0};
      case 1: return {0, 1};
      case 2: return {-1, 0};
      default: return {0, -1};
    }
  }
  return {std::cos(rad), std::sin(rad)};
}
}  // namespace

RigidTransform RigidTransform::rot_x(double rad) {
  const auto [c, s] = cos_sin(rad);
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, c, -s, 0, s, c;
  return {r, Eigen::Vector3d::Zero()};
}

RigidTransform RigidTransform::rot_y(double rad) {
  const auto [c, s] = cos_sin(rad);
  Eigen::Matrix3d r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return {r, Eigen::Vector3d::Zero()};
}

RigidTransform RigidTransform::rot_z(double rad) {
  const auto [c, s] = cos_sin(rad);
  Eigen::Matrix3d r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return {r, Eigen::Vector3d::Zero()};
}

double rotation_error(const Eigen::Matrix3d& r) {
  const double orthonormality = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  return std::max(orthonormality, std::abs(r.determinant() - 1.0));
}

RigidTransform RigidTransform::from_matrix(const Eigen::Matrix4d& m, double tolerance) {
  if (!m.allFinite()) throw InvalidArgument("not a rigid transform: the matrix has a non-finite entry");
  const Eigen::RowVector4d last_row = m.row(3);
  if ((last_row - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > tolerance) {
    std::ostringstream msg;
    msg << "not a rigid transform: the last row is (" << last_row << "), not (0 0 0 1)";
    throw InvalidArgument(msg.str());
  }
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const double orthonormality = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthonormality > tolerance) {
    std::ostringstream msg;
    msg << "not a rigid transform: the rotation's columns are not orthonormal (off by " << orthonormality
        << ", tolerance " << tolerance << ")";
    throw InvalidArgument(msg.str());
  }
  if (r.determinant() < 0) throw InvalidArgument("not a rigid transform: the rotation is a reflection (det < 0)");
  return {r, m.topRightCorner<3, 1>()};
}

Eigen::Matrix4d RigidTransform::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation_;
  m.topRightCorner<3, 1>() = translation_;
  return m;
}

bool RigidTransform::is_approx(const RigidTransform& other, double tolerance) const {
  return (rotation_ - other.rotation_).cwiseAbs().maxCoeff() <= tolerance &&
         (translation_ - other.translation_).cwiseAbs().maxCoeff() <= tolerance;
}

Eigen::Vector3d normalize_homogeneous(const Eigen::Vector4d& point) {
  if (!point.allFinite() || point.w() == 0.0) {
    throw InvalidArgument("cannot normalize a homogeneous point with w = 0 (a point at infinity)");
  }
  return point.head<3>() / point.w();
}

std::ostream& operator<<(std::ostream& os, const RigidTransform& t) {
  const Eigen::IOFormat fmt(6, 0, "  ", "\n", "  [", "]");
  return os << std::fixed << std::setprecision(6) << t.matrix().format(fmt) << std::defaultfloat;
}

}  // namespace headkit
