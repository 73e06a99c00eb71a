// SPDX-License-Identifier: MIT
#include "test_support.hpp"

namespace headkit {
namespace {

// FLANGE after moving for dt with twist (v, w), both in LAB.
Pose<Lab, Flange> advance(const Pose<Lab, Flange>& flange, const FlangeTwist& twist, double dt) {
  const Eigen::Vector3d w = twist.angular_rad_s * dt;
  const Eigen::Matrix3d r = (w.norm() > 0 ? Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix()
                                          : Eigen::Matrix3d::Identity());
  return Pose<Lab, Flange>(RigidTransform(r * flange.rotation(), flange.translation() + twist.linear_mm_s * dt));
}

FlangeTwist random_twist(std::mt19937_64& rng) {
  FlangeTwist t;
  t.linear_mm_s = Eigen::Vector3d(test::uniform(rng, -500, 500), test::uniform(rng, -500, 500),
                                  test::uniform(rng, -500, 500));
  t.angular_rad_s = Eigen::Vector3d(test::uniform(rng, -1.7, 1.7), test::uniform(rng, -1.7, 1.7),
                                    test::uniform(rng, -1.7, 1.7));
  return t;
}

TEST(GazeJacobian, FixationJacobianMatchesFiniteDifferences) {
  auto rng = test::make_rng(70);
  const HeadGeometry h;
  for (int i = 0; i < 2000; ++i) {
    const Point<Flange> p = test::random_fixatable_point(rng);
    const Eigen::Matrix3d j = fixation_jacobian(h, p);
    Eigen::Matrix3d fd;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e(k) = 1e-3;
      const HeadAngles plus = fixate(h, p + e), minus = fixate(h, p + (-e));
      fd.col(k) = Eigen::Vector3d(plus.alt_rad - minus.alt_rad, plus.az_left_rad - minus.az_left_rad,
                                  plus.az_right_rad - minus.az_right_rad) /
                  2e-3;
    }
    ASSERT_LT(test::max_abs_diff(j, fd), 1e-9 + 1e-6 * fd.cwiseAbs().maxCoeff()) << i;
  }
}

TEST(GazeJacobian, RatesMatchFiniteDifferencesOfFixationAlongTheMotion) {
  auto rng = test::make_rng(71);
  const HeadGeometry h;
  for (int i = 0; i < 1000; ++i) {
    const Pose<Lab, Flange> flange(test::random_transform(rng));
    const Point<Lab> target = flange * test::random_fixatable_point(rng);
    const FlangeTwist twist = random_twist(rng);
    const HeadRates rates = gaze_holding_rates(h, flange, target, twist);
    const double dt = 1e-6;
    const HeadAngles plus = fixate(h, advance(flange, twist, dt).inverse() * target);
    const HeadAngles minus = fixate(h, advance(flange, twist, -dt).inverse() * target);
    const Eigen::Vector3d fd((plus.alt_rad - minus.alt_rad) / (2 * dt),
                             (plus.az_left_rad - minus.az_left_rad) / (2 * dt),
                             (plus.az_right_rad - minus.az_right_rad) / (2 * dt));
    const Eigen::Vector3d analytic(rates.alt_rad_s, rates.az_left_rad_s, rates.az_right_rad_s);
    ASSERT_LT((analytic - fd).norm(), 1e-6 * (1 + fd.norm())) << i;
  }
}

TEST(GazeJacobian, ImageJacobianMatchesFiniteDifferences) {
  auto rng = test::make_rng(72);
  const HeadGeometry h;
  const Intrinsics c;
  for (int i = 0; i < 1000; ++i) {
    const Pose<Lab, Flange> flange(test::random_transform(rng));
    const Point<Flange> near_gaze = test::random_fixatable_point(rng);
    const Point<Lab> target = flange * near_gaze;
    const Eye eye = i % 2 ? Eye::left : Eye::right;
    const EyeAngles angles = aim_eye(h, eye, near_gaze + Eigen::Vector3d(50, -30, 0));
    const ImageJacobian j = image_jacobian(h, c, eye, angles, flange, target);
    auto pixel = [&](const Pose<Lab, Flange>& f, const EyeAngles& a) {
      return c.project(cam_pos_transform(h, eye, a.alt_rad, a.az_rad).inverse().apply((f.inverse() * target).vector()));
    };
    const FlangeTwist twist = random_twist(rng);
    const double dt = 1e-6;
    const Eigen::Vector2d fd = (pixel(advance(flange, twist, dt), angles) -
                                pixel(advance(flange, twist, -dt), angles)) /
                               (2 * dt);
    ASSERT_LT((j.flange_twist * twist.stacked() - fd).norm(), 1e-5 * (1 + fd.norm())) << i;
    for (int k = 0; k < 2; ++k) {
      EyeAngles p = angles, m = angles;
      (k == 0 ? p.alt_rad : p.az_rad) += 1e-6;
      (k == 0 ? m.alt_rad : m.az_rad) -= 1e-6;
      const Eigen::Vector2d fd_eye = (pixel(flange, p) - pixel(flange, m)) / 2e-6;
      ASSERT_LT((j.eye_rates.col(k) - fd_eye).norm(), 1e-5 * (1 + fd_eye.norm())) << i << " " << k;
    }
  }
}

TEST(GazeJacobian, CompensatingRatesHoldTheFixatedPointStillInBothImages) {
  // The two Jacobians agree: a fixated point with the gaze-holding rates applied has zero
  // image velocity in both eyes.
  auto rng = test::make_rng(73);
  const HeadGeometry h;
  const Intrinsics c;
  for (int i = 0; i < 1000; ++i) {
    const Pose<Lab, Flange> flange(test::random_transform(rng));
    const Point<Flange> gaze = test::random_fixatable_point(rng);
    const Point<Lab> target = flange * gaze;
    const HeadAngles a = fixate(h, gaze);
    const FlangeTwist twist = random_twist(rng);
    const HeadRates rates = gaze_holding_rates(h, flange, target, twist);
    for (Eye eye : {Eye::left, Eye::right}) {
      const ImageJacobian j = image_jacobian(h, c, eye, {a.alt_rad, a.az_rad(eye)}, flange, target);
      const Eigen::Vector2d eye_rates(rates.alt_rad_s, eye == Eye::left ? rates.az_left_rad_s : rates.az_right_rad_s);
      const Eigen::Vector2d image_velocity = j.flange_twist * twist.stacked() + j.eye_rates * eye_rates;
      const Eigen::Vector2d uncompensated = j.flange_twist * twist.stacked();
      ASSERT_LT(image_velocity.norm(), 1e-6 * (1 + uncompensated.norm())) << i;
    }
  }
}

}  // namespace
}  // namespace headkit
