// SPDX-License-Identifier: MIT
#include "test_support.hpp"

namespace headkit {
namespace {

double deg_diff(double a_rad, double b_rad) { return std::abs(rad_to_deg(angle_difference(a_rad, b_rad))); }

// Rz(-90) Ry(90) Rx(-O) Ry(A) Rz(T), straight from the report's definition (section 7,
// translation leftmost as docs/conventions.md corrects), to hold the library against.
Eigen::Matrix4d tool_by_definition(const ValLocation& l) {
  const RigidTransform t = RigidTransform::translate(l.x_mm, l.y_mm, l.z_mm) * RigidTransform::rot_z(-kPi / 2) *
                           RigidTransform::rot_y(kPi / 2) * RigidTransform::rot_x(-l.o_rad) *
                           RigidTransform::rot_y(l.a_rad) * RigidTransform::rot_z(l.t_rad);
  return t.matrix();
}

ValLocation random_location(std::mt19937_64& rng, double a_margin_deg = 0) {
  return ValLocation::from_degrees(test::uniform(rng, -1500, 1500), test::uniform(rng, -1500, 1500),
                                   test::uniform(rng, -1500, 1500), test::uniform(rng, -180, 180),
                                   test::uniform(rng, -90 + a_margin_deg, 90 - a_margin_deg),
                                   test::uniform(rng, -180, 180));
}

TEST(ValLocation, InitLocationIsTheReportsConstants) {
  const auto v = init_location().to_degrees();
  EXPECT_DOUBLE_EQ(v[0], 650.0);
  EXPECT_DOUBLE_EQ(v[1], 190.13);
  EXPECT_DOUBLE_EQ(v[2], 975.0);
  EXPECT_DOUBLE_EQ(v[3], 90.0);
  EXPECT_DOUBLE_EQ(v[4], -90.0);
  EXPECT_DOUBLE_EQ(v[5], 0.0);
}

TEST(ValLocation, OrientationNinetyMinusNinetyZeroIsTheIdentity) {
  // docs/conventions.md: (O, A, T) = (90, -90, 0) is the identity rotation, so TOOL at INIT is LAB-aligned.
  const Pose<Lab, Tool> tool = tool_in_lab(init_location());
  EXPECT_LT(test::max_abs_diff(tool.rotation(), Eigen::Matrix3d::Identity()), 1e-15);
  EXPECT_LT((tool.translation() - Eigen::Vector3d(650, 190.13, 975)).norm(), 1e-12);
}

TEST(ValLocation, NullToolMakesT6LabAlignedAtZeroJoints) {
  // T6 at JntAng = 0: X along LAB -Z, Y along LAB X, Z along LAB -Y (report 3.2).
  Eigen::Matrix3d t6_zero;
  t6_zero.col(0) = -Eigen::Vector3d::UnitZ();
  t6_zero.col(1) = Eigen::Vector3d::UnitX();
  t6_zero.col(2) = -Eigen::Vector3d::UnitY();
  EXPECT_LT(test::max_abs_diff(t6_zero * null_tool().rotation(), Eigen::Matrix3d::Identity()), 1e-15);
  // The exact NULLTOOL matrix is what the relative formula gives for (0,0,0,90,-90,0).
  EXPECT_TRUE(tool_transform(null_tool_location()).is_approx(null_tool(), 1e-15));
}

TEST(ValLocation, FlangeAxesAtTheZeroPose) {
  // With JntAng = 0 and NULLTOOL, TOOL = LAB axes; FLANGE is X right (LAB X), Y down
  // (LAB -Z), Z forward (LAB +Y), so the cameras look down LAB Y.
  const Pose<Lab, Flange> flange = flange_in_lab(init_location(), null_tool());
  EXPECT_LT((flange.axis_x().vector() - Eigen::Vector3d::UnitX()).norm(), 1e-15);
  EXPECT_LT((flange.axis_y().vector() + Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_LT((flange.axis_z().vector() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  EXPECT_LT((flange.translation() - Eigen::Vector3d(650, 190.13, 975)).norm(), 1e-12);
}

TEST(ValLocation, A8IsRotXMinus90ForNullToolAndIdentityForFlangeTool) {
  EXPECT_TRUE(flange_in_tool(null_tool()).transform().is_approx(RigidTransform::rot_x(-kPi / 2), 1e-15));
  const Pose<T6, Tool> flange_tool = tool_transform(flange_tool_location());
  EXPECT_TRUE(flange_in_tool(flange_tool).transform().is_approx(RigidTransform::identity(), 1e-15));
  EXPECT_TRUE(flange_tool.transform().is_approx(flange_in_t6().transform(), 1e-15));
}

TEST(ValLocation, ForwardMatchesTheReportsDefinition) {
  auto rng = test::make_rng(10);
  for (int i = 0; i < 2000; ++i) {
    const ValLocation l = random_location(rng);
    EXPECT_LT(test::max_abs_diff(tool_in_lab(l).matrix(), tool_by_definition(l)), 1e-12);
  }
}

TEST(ValLocation, LocationToToolToLocationRoundTrips) {
  auto rng = test::make_rng(11);
  for (int i = 0; i < 5000; ++i) {
    const ValLocation l = random_location(rng, 1e-4);
    const ValLocation back = location_of(tool_in_lab(l));
    ASSERT_LT(std::abs(back.x_mm - l.x_mm) + std::abs(back.y_mm - l.y_mm) + std::abs(back.z_mm - l.z_mm), 1e-9);
    ASSERT_LT(deg_diff(back.o_rad, l.o_rad), 1e-6) << i;
    ASSERT_LT(deg_diff(back.a_rad, l.a_rad), 1e-6) << i;
    ASSERT_LT(deg_diff(back.t_rad, l.t_rad), 1e-6) << i;
  }
}

TEST(ValLocation, ToolToLocationToToolRoundTripsForAnyRotation) {
  auto rng = test::make_rng(12);
  for (int i = 0; i < 5000; ++i) {
    const Pose<Lab, Tool> tool(test::random_transform(rng));
    const ValLocation l = location_of(tool);
    ASSERT_GE(l.a_rad, -kPi / 2);
    ASSERT_LE(l.a_rad, kPi / 2);
    ASSERT_GT(l.o_rad, -kPi);
    ASSERT_LE(l.o_rad, kPi);
    ASSERT_GT(l.t_rad, -kPi);
    ASSERT_LE(l.t_rad, kPi);
    ASSERT_TRUE(tool_in_lab(l).is_approx(tool, 1e-9)) << i;
  }
}

TEST(ValLocation, GimbalLockReportsTZeroAndKeepsTheRotation) {
  auto rng = test::make_rng(13);
  for (double a_deg : {-90.0, 90.0}) {
    for (int i = 0; i < 1000; ++i) {
      const ValLocation l = ValLocation::from_degrees(1, 2, 3, test::uniform(rng, -180, 180), a_deg,
                                                      test::uniform(rng, -180, 180));
      const Pose<Lab, Tool> tool = tool_in_lab(l);
      const ValLocation back = location_of(tool);
      ASSERT_EQ(back.t_rad, 0.0);
      ASSERT_NEAR(rad_to_deg(back.a_rad), a_deg, 1e-9);
      ASSERT_TRUE(tool_in_lab(back).is_approx(tool, 1e-9)) << i;
    }
  }
  // VAL at the zero pose: identity rotation reads back as exactly (90, -90, 0).
  const auto v = location_of(tool_in_lab(init_location())).to_degrees();
  EXPECT_NEAR(v[3], 90.0, 1e-12);
  EXPECT_NEAR(v[4], -90.0, 1e-12);
  EXPECT_EQ(v[5], 0.0);
}

TEST(ValLocation, NearGimbalLockTheRotationStillRoundTrips) {
  auto rng = test::make_rng(14);
  for (int i = 0; i < 2000; ++i) {
    const double a_deg = (i % 2 ? 90.0 : -90.0) -
                         std::copysign(std::pow(10.0, test::uniform(rng, -14, -3)), i % 2 ? 1.0 : -1.0);
    const ValLocation l = ValLocation::from_degrees(0, 0, 0, test::uniform(rng, -180, 180), a_deg,
                                                    test::uniform(rng, -180, 180));
    ASSERT_TRUE(tool_in_lab(location_of(tool_in_lab(l))).is_approx(tool_in_lab(l), 1e-9)) << a_deg;
  }
}

TEST(ValLocation, RelativeFormRoundTrips) {
  auto rng = test::make_rng(15);
  for (int i = 0; i < 3000; ++i) {
    const ValLocation l = random_location(rng, 1e-4);
    const ValLocation back = relative_location_of(tool_transform(l));
    ASSERT_LT(deg_diff(back.o_rad, l.o_rad) + deg_diff(back.a_rad, l.a_rad) + deg_diff(back.t_rad, l.t_rad), 1e-6);
    const Pose<T6, Tool> any(test::random_transform(rng));
    ASSERT_TRUE(tool_transform(relative_location_of(any)).is_approx(any, 1e-9));
  }
  // NULLTOOL and FLANGE read back as the report's relative locations.
  const auto n = relative_location_of(null_tool()).to_degrees();
  EXPECT_NEAR(n[3], 90, 1e-12);
  EXPECT_NEAR(n[4], -90, 1e-12);
  EXPECT_NEAR(n[5], 0, 1e-12);
  const auto f = relative_location_of(Pose<T6, Tool>(flange_in_t6().transform())).to_degrees();
  EXPECT_NEAR(std::abs(f[3]), 180, 1e-9);  // -180 and 180 are the same O; (-180, 180] says 180
  EXPECT_NEAR(f[4], 0, 1e-9);
  EXPECT_NEAR(f[5], -90, 1e-9);
}

TEST(ValLocation, TheReportsSection9TwistFormulaGives180MinusT) {
  // docs/conventions.md: the report's T = atan2(D21, D20) comes out as 180 - T. Pin that, so the
  // correction is a checked fact and not a belief.
  auto rng = test::make_rng(16);
  for (int i = 0; i < 1000; ++i) {
    const ValLocation l = random_location(rng, 1);
    const Eigen::Matrix3d d = tool_in_lab(l).rotation();
    const double report_t = std::atan2(d(2, 1), d(2, 0));
    ASSERT_LT(deg_diff(report_t, kPi - l.t_rad), 1e-9);
    ASSERT_LT(deg_diff(location_of(tool_in_lab(l)).t_rad, l.t_rad), 1e-9);
  }
}

TEST(ValLocation, T6FromToolAndToolTransform) {
  auto rng = test::make_rng(17);
  for (int i = 0; i < 500; ++i) {
    const Pose<Lab, T6> t6(test::random_transform(rng));
    const Pose<T6, Tool> tool(test::random_transform(rng, 300));
    EXPECT_TRUE(t6_in_lab(t6 * tool, tool).is_approx(t6, 1e-9));
    // FLANGE does not depend on which tool is in force.
    EXPECT_TRUE(((t6 * tool) * flange_in_tool(tool)).is_approx(t6 * flange_in_t6(), 1e-9));
  }
}

TEST(ValLocation, NonFiniteLocationIsRejected) {
  EXPECT_THROW(tool_in_lab(ValLocation::from_degrees(0, std::nan(""), 0, 0, 0, 0)), InvalidArgument);
  EXPECT_THROW(tool_transform(ValLocation::from_degrees(0, 0, 0, 0, INFINITY, 0)), InvalidArgument);
}

}  // namespace
}  // namespace headkit
