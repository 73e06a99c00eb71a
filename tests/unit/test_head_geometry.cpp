// SPDX-License-Identifier: MIT
#include "test_support.hpp"

namespace headkit {
namespace {

// A9 ... A14 multiplied out one link at a time, as Table 1 and section 6 define them.
RigidTransform cam_pos_by_chain(const HeadGeometry& h, Eye eye, double alt, double az) {
  return RigidTransform::translate(0, h.neck_offset_mm, 0) * RigidTransform::translate(h.eye_offset_mm(eye), 0, 0) *
         RigidTransform::rot_x(alt) * RigidTransform::translate(0, h.alt_offset_mm, 0) * RigidTransform::rot_y(az) *
         RigidTransform::translate(0, 0, h.az_offset_mm);
}

TEST(HeadGeometry, DefaultsAreTheReportsConstants) {
  const HeadGeometry h;
  EXPECT_EQ(h.neck_offset_mm, -149.2);
  EXPECT_EQ(h.left_offset_mm, -12.7);
  EXPECT_EQ(h.right_offset_mm, 152.4);
  EXPECT_EQ(h.alt_offset_mm, -65.1);
  EXPECT_EQ(h.az_offset_mm, 34.9);
}

TEST(HeadGeometry, ClosedFormEqualsTheLinkChain) {
  auto rng = test::make_rng(20);
  const HeadGeometry h;
  for (int i = 0; i < 2000; ++i) {
    const double alt = test::uniform(rng, -kPi, kPi), az = test::uniform(rng, -kPi, kPi);
    for (Eye eye : {Eye::left, Eye::right}) {
      ASSERT_TRUE(cam_pos_transform(h, eye, alt, az).is_approx(cam_pos_by_chain(h, eye, alt, az), 1e-12));
    }
  }
}

TEST(HeadGeometry, CamerasLookDownLabYAtTheZeroPose) {
  const HeadGeometry h;
  const Pose<Lab, Flange> flange = flange_in_lab(init_location(), null_tool());
  const Pose<Lab, CamL> left = flange * cam_pos<Eye::left>(h, 0, 0);
  const Pose<Lab, CamR> right = flange * cam_pos<Eye::right>(h, 0, 0);
  EXPECT_LT((left.axis_z().vector() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  EXPECT_LT((right.axis_z().vector() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  // Image X right (LAB X) and Y down (LAB -Z).
  EXPECT_LT((left.axis_x().vector() - Eigen::Vector3d::UnitX()).norm(), 1e-15);
  EXPECT_LT((left.axis_y().vector() + Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  // The right eye is 165.1 mm to the right of the left one.
  EXPECT_NEAR((right.origin() - left.origin()).x(), 165.1, 1e-9);
  // The lens is AZ_OFFSET in front of the yaw axis, ALT_OFFSET and NECK from FLANGE.
  EXPECT_LT((cam_pos<Eye::left>(h, 0, 0).translation() - Eigen::Vector3d(-12.7, -149.2 - 65.1, 34.9)).norm(), 1e-12);
}

TEST(HeadGeometry, PositiveAltitudeLooksUpAndPositiveAzimuthLooksRight) {
  const HeadGeometry h;
  const Eigen::Vector3d up = cam_pos_transform(h, Eye::left, 0.1, 0).rotation().col(2);
  const Eigen::Vector3d right = cam_pos_transform(h, Eye::left, 0, 0.1).rotation().col(2);
  EXPECT_LT(up.y(), 0);  // FLANGE Y is down
  EXPECT_GT(right.x(), 0);
}

TEST(HeadGeometry, CamAxisIsTheRigidPartOfTheChain) {
  const HeadGeometry h;
  EXPECT_LT((cam_axis<Eye::right>(h).translation() - Eigen::Vector3d(152.4, -149.2, 0)).norm(), 1e-15);
}

TEST(HeadGeometry, AnglesFromCamPosRoundTrip) {
  auto rng = test::make_rng(21);
  const HeadGeometry h;
  for (int i = 0; i < 5000; ++i) {
    const double alt = test::uniform(rng, -kPi / 2 + 1e-6, kPi / 2 - 1e-6);
    const double az = test::uniform(rng, -kPi / 2 + 1e-6, kPi / 2 - 1e-6);
    const Eye eye = i % 2 ? Eye::left : Eye::right;
    const EyeAngles back = cam_pos_angles(h, eye, cam_pos_transform(h, eye, alt, az));
    ASSERT_NEAR(back.alt_rad, alt, 1e-12);
    ASSERT_NEAR(back.az_rad, az, 1e-12);
  }
}

TEST(HeadGeometry, RejectsATransformNoAnglesProduce) {
  auto rng = test::make_rng(22);
  const HeadGeometry h;
  const RigidTransform good = cam_pos_transform(h, Eye::left, 0.2, -0.3);
  // Shifted 1 mm: the rotation is fine, the position is not on the head.
  const RigidTransform shifted(good.rotation(), good.translation() + Eigen::Vector3d(0, 0, 1));
  EXPECT_THROW(cam_pos_angles(h, Eye::left, shifted), InvalidArgument);
  // A roll about the optic axis is not an (alt, az) rotation.
  const RigidTransform rolled = good * RigidTransform::rot_z(0.05);
  EXPECT_THROW(cam_pos_angles(h, Eye::left, rolled), InvalidArgument);
  // The left eye's CamPos is not the right eye's.
  EXPECT_THROW(cam_pos_angles(h, Eye::right, good), InvalidArgument);
  for (int i = 0; i < 200; ++i) {
    EXPECT_THROW(cam_pos_angles(h, Eye::left, test::random_transform(rng)), InvalidArgument);
  }
  try {
    cam_pos_angles(h, Eye::left, shifted);
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("off by 1 mm"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace headkit
