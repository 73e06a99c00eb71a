// SPDX-License-Identifier: MIT
#include "test_support.hpp"

namespace headkit {
namespace {

JointAngles random_joints(std::mt19937_64& rng) {
  JointAngles j;
  for (double& q : j.rad) q = test::uniform(rng, -kPi, kPi);
  return j;
}

TEST(Puma, ZeroJointsGiveTheReportsInitLocation) {
  const PumaParameters arm = PumaParameters::puma760();
  const auto v = location_from_joints(arm, JointAngles{}).to_degrees();
  const auto init = init_location().to_degrees();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(v[k], init[k], 1e-12) << k;
  for (int k = 3; k < 6; ++k) EXPECT_NEAR(v[k], init[k], 1e-12) << k;
}

TEST(Puma, T6AtZeroJointsHasTheReportsAxes) {
  const Pose<Lab, T6> t6 = t6_from_joints(PumaParameters::puma760(), JointAngles{});
  EXPECT_LT((t6.axis_x().vector() + Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_LT((t6.axis_y().vector() - Eigen::Vector3d::UnitX()).norm(), 1e-15);
  EXPECT_LT((t6.axis_z().vector() + Eigen::Vector3d::UnitY()).norm(), 1e-15);
}

TEST(Puma, ReadyPoseStandsTheArmStraightUp) {
  // VAL's READY (0, -90, 90, 0, 0, 0): upper arm, forearm and tool all vertical above the
  // shoulder: x = 0, y = the shoulder offset, z = 650 + 600 + 375.
  const PumaParameters arm = PumaParameters::puma760();
  const auto v = location_from_joints(arm, ready_joint_angles()).to_degrees();
  EXPECT_NEAR(v[0], 0, 1e-9);
  EXPECT_NEAR(v[1], 190.13, 1e-9);
  EXPECT_NEAR(v[2], 1625, 1e-9);
  EXPECT_NEAR(v[3], 90, 1e-9);
  EXPECT_NEAR(v[4], -90, 1e-9);
}

TEST(Puma, WristJointsDoNotMoveTheWristCentre) {
  auto rng = test::make_rng(60);
  const PumaParameters arm = PumaParameters::puma760();
  for (int i = 0; i < 1000; ++i) {
    JointAngles a = random_joints(rng), b = a;
    b.rad[3] = test::uniform(rng, -kPi, kPi);
    b.rad[4] = test::uniform(rng, -kPi, kPi);
    b.rad[5] = test::uniform(rng, -kPi, kPi);
    ASSERT_LT((wrist_centre_from_joints(arm, a) - wrist_centre_from_joints(arm, b)).norm(), 1e-9);
    // The TOOL origin stays 375 mm (and the 0.13 mm calibration) from the wrist centre.
    const double r = (tool_from_joints(arm, a).origin() - wrist_centre_from_joints(arm, a)).norm();
    ASSERT_NEAR(r, std::hypot(375.0, 0.13), 1e-9);
  }
}

TEST(Puma, ShoulderToWristDistanceDependsOnlyOnTheElbow) {
  auto rng = test::make_rng(61);
  const PumaParameters arm = PumaParameters::puma760();
  for (int i = 0; i < 1000; ++i) {
    JointAngles a = random_joints(rng);
    const double elbow = a.rad[2];
    // Law of cosines with the elbow at 90 deg to the upper arm at q3 = 0, plus the shoulder offset.
    const double reach2 = 650.0 * 650 + 600.0 * 600 - 2 * 650.0 * 600 * std::cos(kPi / 2 + elbow) + 190.0 * 190;
    ASSERT_NEAR(wrist_centre_from_joints(arm, a).vector().squaredNorm(), reach2, 1e-6);
  }
}

TEST(Puma, JointOneTurnsTheArmAboutLabZ) {
  const PumaParameters arm = PumaParameters::puma760();
  JointAngles j;
  j.rad[0] = kPi / 2;
  const Point<Lab> p = tool_from_joints(arm, j).origin();
  EXPECT_NEAR(p.x(), -190.13, 1e-9);
  EXPECT_NEAR(p.y(), 650, 1e-9);
  EXPECT_NEAR(p.z(), 975, 1e-9);
}

TEST(Puma, JointSixTwistsTheToolAboutItsOwnZ) {
  auto rng = test::make_rng(62);
  const PumaParameters arm = PumaParameters::puma760();
  for (int i = 0; i < 200; ++i) {
    JointAngles a = random_joints(rng), b = a;
    const double twist = test::uniform(rng, -1, 1);
    b.rad[5] += twist;
    const Pose<Tool, Tool> relative = tool_from_joints(arm, a).inverse() * tool_from_joints(arm, b);
    // The 0.13 mm calibration offset sits off the J6 axis, so compare rotations only.
    ASSERT_LT(test::max_abs_diff(relative.rotation(), RigidTransform::rot_z(twist).rotation()), 1e-12);
  }
}

TEST(Puma, LocationRoundTripsThroughTheToolMatrix) {
  auto rng = test::make_rng(63);
  const PumaParameters arm = PumaParameters::puma760();
  for (int i = 0; i < 1000; ++i) {
    const JointAngles j = random_joints(rng);
    const Pose<Lab, Tool> tool = tool_from_joints(arm, j);
    ASSERT_TRUE(tool_in_lab(location_from_joints(arm, j)).is_approx(tool, 1e-9));
  }
}

TEST(Puma, ParametersAreAConfigurableTable) {
  PumaParameters arm = PumaParameters::puma760();
  arm.joints[3].d_mm = 433.07;  // a PUMA 560 forearm
  EXPECT_NEAR(location_from_joints(arm, JointAngles{}).z_mm, 433.07 + 375, 1e-9);
  arm = PumaParameters::puma760();
  arm.joints[0].direction = -1;
  JointAngles j;
  j.rad[0] = kPi / 2;
  EXPECT_NEAR(tool_from_joints(arm, j).origin().x(), 190.13, 1e-9);
  JointAngles bad;
  bad.rad[2] = std::nan("");
  EXPECT_THROW(t6_from_joints(arm, bad), InvalidArgument);
}

}  // namespace
}  // namespace headkit
