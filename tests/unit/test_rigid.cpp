// SPDX-License-Identifier: MIT
#include "test_support.hpp"

namespace headkit {
namespace {

TEST(Rigid, ElementaryRotationsAreRightHandedAndActive) {
  // Rot_x(90) takes Y to Z, Rot_y(90) takes Z to X, Rot_z(90) takes X to Y.
  EXPECT_LT((RigidTransform::rot_x(kPi / 2).apply(Eigen::Vector3d::UnitY()) - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_LT((RigidTransform::rot_y(kPi / 2).apply(Eigen::Vector3d::UnitZ()) - Eigen::Vector3d::UnitX()).norm(), 1e-15);
  EXPECT_LT((RigidTransform::rot_z(kPi / 2).apply(Eigen::Vector3d::UnitX()) - Eigen::Vector3d::UnitY()).norm(), 1e-15);
}

TEST(Rigid, QuarterTurnsAreExact) {
  // The report's frames are full of 90-degree turns; their zeros must be exact zeros.
  const Eigen::Matrix3d r = RigidTransform::rot_x(deg_to_rad(-90)).rotation();
  Eigen::Matrix3d expected;
  expected << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  EXPECT_EQ(r, expected);
  EXPECT_EQ(RigidTransform::rot_z(deg_to_rad(180)).rotation()(0, 0), -1.0);
  EXPECT_EQ(RigidTransform::rot_y(deg_to_rad(270)).rotation()(0, 2), -1.0);
}

TEST(Rigid, AgreesWithEigenAngleAxisAtRandomAngles) {
  auto rng = test::make_rng(1);
  for (int i = 0; i < 1000; ++i) {
    const double a = test::uniform(rng, -10, 10);
    EXPECT_LT(test::max_abs_diff(RigidTransform::rot_x(a).rotation(),
                                 Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix()),
              1e-15);
    EXPECT_LT(test::max_abs_diff(RigidTransform::rot_y(a).rotation(),
                                 Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix()),
              1e-15);
    EXPECT_LT(test::max_abs_diff(RigidTransform::rot_z(a).rotation(),
                                 Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix()),
              1e-15);
  }
}

TEST(Rigid, ComposeInvertAndApplyMatchFourByFourMatrices) {
  auto rng = test::make_rng(2);
  for (int i = 0; i < 1000; ++i) {
    const RigidTransform a = test::random_transform(rng), b = test::random_transform(rng);
    const Eigen::Vector3d p(test::uniform(rng, -1e3, 1e3), test::uniform(rng, -1e3, 1e3),
                            test::uniform(rng, -1e3, 1e3));
    EXPECT_LT(test::max_abs_diff((a * b).matrix(), a.matrix() * b.matrix()), 1e-9);
    EXPECT_LT(test::max_abs_diff(a.inverse().matrix(), a.matrix().inverse()), 1e-9);
    EXPECT_LT((a.apply(p) - (a.matrix() * p.homogeneous()).head<3>()).norm(), 1e-9);
    EXPECT_TRUE((a * a.inverse()).is_approx(RigidTransform::identity(), 1e-12 * 1000));
  }
}

TEST(Rigid, InPlaceFormsPostMultiply) {
  RigidTransform t = RigidTransform::translate(1, 2, 3);
  t.rotate_z(kPi / 2).translate_by(10, 0, 0);
  // Moving 10 along the rotated X (= old Y) from (1, 2, 3).
  EXPECT_LT((t.translation() - Eigen::Vector3d(1, 12, 3)).norm(), 1e-12);
}

TEST(Rigid, SkewSymmetricIsTheCrossProduct) {
  auto rng = test::make_rng(5);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d v(test::uniform(rng, -5, 5), test::uniform(rng, -5, 5), test::uniform(rng, -5, 5));
    const Eigen::Vector3d w(test::uniform(rng, -5, 5), test::uniform(rng, -5, 5), test::uniform(rng, -5, 5));
    EXPECT_LT((skew_symmetric(v) * w - v.cross(w)).norm(), 1e-13);
  }
}

TEST(Rigid, NormalizeHomogeneous) {
  EXPECT_LT((normalize_homogeneous(Eigen::Vector4d(2, 4, 6, 2)) - Eigen::Vector3d(1, 2, 3)).norm(), 1e-15);
  EXPECT_THROW(normalize_homogeneous(Eigen::Vector4d(1, 2, 3, 0)), InvalidArgument);
}

TEST(Rigid, FromMatrixRejectsWhatIsNotRigidAndSaysWhy) {
  auto rng = test::make_rng(3);
  const RigidTransform good = test::random_transform(rng);
  EXPECT_TRUE(RigidTransform::from_matrix(good.matrix()).is_approx(good, 0));

  auto message_of = [](const Eigen::Matrix4d& m) {
    try {
      RigidTransform::from_matrix(m);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  Eigen::Matrix4d scaled = good.matrix();
  scaled.topLeftCorner<3, 3>() *= 1.01;
  EXPECT_NE(message_of(scaled).find("orthonormal"), std::string::npos);
  Eigen::Matrix4d reflected = good.matrix();
  reflected.col(0) *= -1;
  EXPECT_NE(message_of(reflected).find("reflection"), std::string::npos);
  Eigen::Matrix4d bad_row = good.matrix();
  bad_row(3, 0) = 0.5;
  EXPECT_NE(message_of(bad_row).find("last row"), std::string::npos);
  Eigen::Matrix4d nan = good.matrix();
  nan(1, 3) = std::nan("");
  EXPECT_NE(message_of(nan).find("non-finite"), std::string::npos);
}

TEST(Pose, TypedCompositionFollowsTheFrames) {
  auto rng = test::make_rng(4);
  const Pose<Lab, Flange> flange(test::random_transform(rng));
  const Pose<Flange, CamL> cam(test::random_transform(rng));
  const Pose<Lab, CamL> cam_in_lab = flange * cam;
  const Point<CamL> p(1, 2, 3);
  EXPECT_LT(((cam_in_lab * p) - (flange * (cam * p))).norm(), 1e-9);
  const Point<CamL> back = cam_in_lab.inverse() * (cam_in_lab * p);
  EXPECT_LT((back - p).norm(), 1e-9);
  // Directions rotate but do not translate.
  const Direction<Lab> d = cam_in_lab * Direction<CamL>(0, 0, 1);
  EXPECT_LT((d.vector() - cam_in_lab.rotation().col(2)).norm(), 1e-15);
}

}  // namespace
}  // namespace headkit
