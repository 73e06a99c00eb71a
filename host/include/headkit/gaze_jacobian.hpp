// SPDX-License-Identifier: MIT
// The report's "one obvious lack": at what rates to move the eyes so they stay on a
// point while the head (FLANGE) moves, and how a point moves in the image.
#pragma once

#include "headkit/aiming.hpp"
#include "headkit/camera.hpp"
#include "headkit/head_geometry.hpp"

namespace headkit {

// The motion of FLANGE: its origin's velocity and its angular velocity, both in LAB.
struct FlangeTwist {
  Eigen::Vector3d linear_mm_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_rad_s = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 1> stacked() const {
    Eigen::Matrix<double, 6, 1> v;
    v << linear_mm_s, angular_rad_s;
    return v;
  }
};

struct HeadRates {
  double alt_rad_s = 0;
  double az_left_rad_s = 0;
  double az_right_rad_s = 0;
};

// d(alt, az_L, az_R) / d(target in FLANGE), 3 x 3, from the section 10 closed form.
Eigen::Matrix3d fixation_jacobian(const HeadGeometry& head, const Point<Flange>& target);

// d(target in FLANGE)/dt = M [v; w] for a LAB point fixed while FLANGE moves: 3 x 6.
Eigen::Matrix<double, 3, 6> flange_point_velocity_jacobian(const Pose<Lab, Flange>& flange, const Point<Lab>& target);

// The gaze Jacobian G (3 x 6): the head rates G [v; w] that keep both eyes fixated on a
// LAB point while FLANGE moves with twist (v, w).
Eigen::Matrix<double, 3, 6> gaze_jacobian(const HeadGeometry& head, const Pose<Lab, Flange>& flange,
                                          const Point<Lab>& target);
HeadRates gaze_holding_rates(const HeadGeometry& head, const Pose<Lab, Flange>& flange, const Point<Lab>& target,
                             const FlangeTwist& twist);

// The image Jacobian of a LAB point in one eye: its pixel velocity is
//   flange_twist * [v; w] + eye_rates * [d alt, d az]   (px/s).
struct ImageJacobian {
  Eigen::Matrix<double, 2, 6> flange_twist;
  Eigen::Matrix2d eye_rates;
};
ImageJacobian image_jacobian(const HeadGeometry& head, const Intrinsics& camera, Eye eye, const EyeAngles& angles,
                             const Pose<Lab, Flange>& flange, const Point<Lab>& target);

}  // namespace headkit
