// SPDX-License-Identifier: MIT
// Frame-typed rigid transforms and points. Pose<To, From> maps coordinates in From to
// coordinates in To; read it as "From expressed in To" (Pose<Lab, Flange> is the report's
// T8, FLANGE in LAB). Composition only compiles when the inner frames match:
//     Pose<Lab, Flange> * Pose<Flange, CamL>  -> Pose<Lab, CamL>
//     Pose<Lab, Flange> * Pose<Lab, CamL>     -> does not compile
// and a pose only applies to a point of its From frame.
#pragma once

#include <ostream>

#include "headkit/frames.hpp"
#include "headkit/rigid.hpp"

namespace headkit {

template <class F>
class Direction;

// A point with its frame in its type.
template <class F>
class Point {
 public:
  using Frame = F;
  Point() : xyz_(Eigen::Vector3d::Zero()) {}
  explicit Point(const Eigen::Vector3d& xyz_mm) : xyz_(xyz_mm) {}
  Point(double x_mm, double y_mm, double z_mm) : xyz_(x_mm, y_mm, z_mm) {}

  const Eigen::Vector3d& vector() const { return xyz_; }
  double x() const { return xyz_.x(); }
  double y() const { return xyz_.y(); }
  double z() const { return xyz_.z(); }
  Eigen::Vector4d homogeneous() const { return xyz_.homogeneous(); }

  // Difference of two points of one frame is a displacement in that frame.
  Eigen::Vector3d operator-(const Point& rhs) const { return xyz_ - rhs.xyz_; }
  Point operator+(const Eigen::Vector3d& displacement_mm) const { return Point(xyz_ + displacement_mm); }

 private:
  Eigen::Vector3d xyz_;
};

// A free vector (direction or displacement) in a frame: poses rotate it, never translate it.
template <class F>
class Direction {
 public:
  using Frame = F;
  Direction() : xyz_(Eigen::Vector3d::UnitZ()) {}
  explicit Direction(const Eigen::Vector3d& xyz) : xyz_(xyz) {}
  Direction(double x, double y, double z) : xyz_(x, y, z) {}
  const Eigen::Vector3d& vector() const { return xyz_; }
  Direction normalized() const { return Direction(xyz_.normalized()); }

 private:
  Eigen::Vector3d xyz_;
};

template <class To, class From>
class Pose {
 public:
  using ToFrame = To;
  using FromFrame = From;

  Pose() = default;
  explicit Pose(const RigidTransform& transform) : transform_(transform) {}

  static Pose identity() { return Pose(); }
  static Pose from_matrix(const Eigen::Matrix4d& m, double tolerance = 1e-6) {
    return Pose(RigidTransform::from_matrix(m, tolerance));
  }

  const RigidTransform& transform() const { return transform_; }
  const Eigen::Matrix3d& rotation() const { return transform_.rotation(); }
  const Eigen::Vector3d& translation() const { return transform_.translation(); }
  Eigen::Matrix4d matrix() const { return transform_.matrix(); }

  // From's origin and axes expressed in To (the report's columns of a CS transform).
  Point<To> origin() const { return Point<To>(transform_.translation()); }
  Direction<To> axis_x() const { return Direction<To>(rotation().col(0)); }
  Direction<To> axis_y() const { return Direction<To>(rotation().col(1)); }
  Direction<To> axis_z() const { return Direction<To>(rotation().col(2)); }

  Pose<From, To> inverse() const { return Pose<From, To>(transform_.inverse()); }

  template <class Inner>
  Pose<To, Inner> operator*(const Pose<From, Inner>& rhs) const {
    return Pose<To, Inner>(transform_ * rhs.transform());
  }
  Point<To> operator*(const Point<From>& p) const { return Point<To>(transform_.apply(p.vector())); }
  Direction<To> operator*(const Direction<From>& d) const {
    return Direction<To>(transform_.apply_to_direction(d.vector()));
  }

  bool is_approx(const Pose& other, double tolerance = 1e-9) const {
    return transform_.is_approx(other.transform_, tolerance);
  }

 private:
  RigidTransform transform_;
};

std::ostream& operator<<(std::ostream& os, const RigidTransform& t);

template <class To, class From>
std::ostream& operator<<(std::ostream& os, const Pose<To, From>& pose) {
  return os << From::name << " in " << To::name << ":\n" << pose.transform();
}

template <class F>
std::ostream& operator<<(std::ostream& os, const Point<F>& p) {
  return os << F::name << "(" << p.x() << ", " << p.y() << ", " << p.z() << ") mm";
}

}  // namespace headkit
