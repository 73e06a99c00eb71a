// SPDX-License-Identifier: MIT
// Untyped rigid transforms on Eigen: the report's section 14 library (rotations about
// x/y/z, translate, invert, compose, transform a point, normalize a homogeneous point).
// Frame-typed poses (pose.hpp) are built from these; chains of link transforms such as
// A9 ... A14 are written with them and then tagged with the frames they connect.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace headkit {

// A rotation followed by a translation: x -> R x + t (the report's "rotate first, then
// translate"). Stored as R and t rather than a 4x4 so composing costs 27+9 multiplies.
class RigidTransform {
 public:
  RigidTransform() : rotation_(Eigen::Matrix3d::Identity()), translation_(Eigen::Vector3d::Zero()) {}
  RigidTransform(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation)
      : rotation_(rotation), translation_(translation) {}

  static RigidTransform identity() { return {}; }
  static RigidTransform rot_x(double rad);
  static RigidTransform rot_y(double rad);
  static RigidTransform rot_z(double rad);
  static RigidTransform translate(double x_mm, double y_mm, double z_mm) {
    return {Eigen::Matrix3d::Identity(), Eigen::Vector3d(x_mm, y_mm, z_mm)};
  }

  // A homogeneous 4x4 matrix checked to be rigid: finite, last row (0 0 0 1), rotation
  // orthonormal with determinant +1, each within tolerance. Throws InvalidArgument
  // naming the first property that fails.
  static RigidTransform from_matrix(const Eigen::Matrix4d& m, double tolerance = 1e-6);

  const Eigen::Matrix3d& rotation() const { return rotation_; }
  const Eigen::Vector3d& translation() const { return translation_; }
  Eigen::Matrix4d matrix() const;

  RigidTransform inverse() const {
    const Eigen::Matrix3d rt = rotation_.transpose();
    return {rt, -(rt * translation_)};
  }
  RigidTransform operator*(const RigidTransform& rhs) const {
    return {rotation_ * rhs.rotation_, rotation_ * rhs.translation_ + translation_};
  }
  Eigen::Vector3d apply(const Eigen::Vector3d& point) const { return rotation_ * point + translation_; }
  Eigen::Vector3d apply_to_direction(const Eigen::Vector3d& direction) const { return rotation_ * direction; }

  // Section 14's in-place forms, post-multiplying (the move is made in this frame).
  RigidTransform& rotate_x(double rad) { return *this = *this * rot_x(rad); }
  RigidTransform& rotate_y(double rad) { return *this = *this * rot_y(rad); }
  RigidTransform& rotate_z(double rad) { return *this = *this * rot_z(rad); }
  RigidTransform& translate_by(double x_mm, double y_mm, double z_mm) {
    return *this = *this * translate(x_mm, y_mm, z_mm);
  }

  bool is_approx(const RigidTransform& other, double tolerance = 1e-9) const;

 private:
  Eigen::Matrix3d rotation_;
  Eigen::Vector3d translation_;
};

// The report's norm(): scales (x, y, z, w) by 1/w. A point at infinity (w == 0 or not
// finite) has no Cartesian form and throws InvalidArgument.
Eigen::Vector3d normalize_homogeneous(const Eigen::Vector4d& point);

// [v]x, the matrix of the cross product: skew_symmetric(v) * w == v.cross(w).
inline Eigen::Matrix3d skew_symmetric(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Largest deviation of R^T R from I and of det R from 1: how far from a rotation.
double rotation_error(const Eigen::Matrix3d& r);

}  // namespace headkit
