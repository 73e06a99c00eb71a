// SPDX-License-Identifier: MIT
#include <sstream>

#include "test_support.hpp"

namespace headkit {
namespace {

TEST(RobotState, StartsAtInitWithNullTool) {
  const RobotConfig robot;
  EXPECT_EQ(robot.mode(), RobotMode::simulated);
  EXPECT_TRUE(robot.flange_in_lab().is_approx(flange_in_lab(init_location(), null_tool()), 1e-12));
  EXPECT_TRUE(robot.flange_in_tool().transform().is_approx(RigidTransform::rot_x(-kPi / 2), 1e-15));
  EXPECT_TRUE((robot.flange_in_lab() * robot.lab_in_flange()).is_approx(Pose<Lab, Lab>(), 1e-12));
}

TEST(RobotState, CachedFramesEqualTheDirectComputation) {
  auto rng = test::make_rng(80);
  RobotConfig robot;
  for (int i = 0; i < 300; ++i) {
    const ValLocation loc = location_of(Pose<Lab, Tool>(test::random_transform(rng)));
    robot.move_to(loc);
    const HeadAngles angles{test::uniform(rng, -1, 1), test::uniform(rng, -1, 1), test::uniform(rng, -1, 1)};
    robot.move_head(angles);
    const Pose<Lab, CamL> direct = flange_in_lab(loc, null_tool()) * cam_pos<Eye::left>(HeadGeometry{}, angles);
    ASSERT_TRUE(robot.camera_in_lab<Eye::left>().is_approx(direct, 1e-9));
    ASSERT_TRUE((robot.head().cam_pos<Eye::right>() * robot.head().cam_pos_inverse<Eye::right>())
                    .is_approx(Pose<Flange, Flange>(), 1e-12));
  }
}

TEST(RobotState, SettingTheToolKeepsT6AndFlangeAndChangesTheLocation) {
  auto rng = test::make_rng(81);
  RobotConfig robot;
  robot.move_joints(JointAngles::from_degrees({10, -20, 30, 5, -15, 40}));
  const Pose<Lab, Flange> flange_before = robot.flange_in_lab();
  const Pose<Lab, T6> t6_before = robot.t6_in_lab();
  // TOOL = FLANGE: A8 becomes the identity and TOOL coincides with FLANGE.
  robot.set_tool(flange_tool_location());
  EXPECT_TRUE(robot.flange_in_tool().transform().is_approx(RigidTransform::identity(), 1e-12));
  EXPECT_TRUE(robot.flange_in_lab().is_approx(flange_before, 1e-9));
  EXPECT_TRUE(robot.t6_in_lab().is_approx(t6_before, 1e-9));
  EXPECT_TRUE(robot.tool_in_lab().transform().is_approx(flange_before.transform(), 1e-9));
  // A remote tool point 500 mm out.
  robot.set_tool(ValLocation::from_degrees(0, 0, 500, 90, -90, 0));
  EXPECT_TRUE(robot.flange_in_lab().is_approx(flange_before, 1e-9));
  EXPECT_NEAR((robot.tool_in_lab().origin() - robot.t6_in_lab().origin()).norm(), 500, 1e-9);
  (void)rng;
}

TEST(RobotState, MoveJointsUsesForwardKinematics) {
  RobotConfig robot;
  robot.move_joints(JointAngles{});
  EXPECT_TRUE(tool_in_lab(robot.location()).is_approx(tool_in_lab(init_location()), 1e-9));
  ASSERT_TRUE(robot.joints().has_value());
  robot.move_to(init_location());
  EXPECT_FALSE(robot.joints().has_value());
}

class RecordingDriver : public ArmDriver {
 public:
  ValLocation move_to(const ValLocation& target) override {
    ++moves;
    ValLocation reached = target;
    reached.x_mm += 0.5;  // a real arm does not land exactly where asked
    return reached;
  }
  ValLocation move_joints(const JointAngles& j) override {
    ++moves;
    return location_from_joints(PumaParameters::puma760(), j);
  }
  void set_tool(const ValLocation&) override { ++tools; }
  int moves = 0, tools = 0;
};

TEST(RobotState, DeviceModeMovesTheArmAndUsesWhereItReallyWent) {
  RobotConfig robot(RobotMode::device);
  EXPECT_THROW(robot.move_to(init_location()), Error);  // no driver attached
  auto driver = std::make_shared<RecordingDriver>();
  robot.attach_driver(driver);
  robot.move_to(init_location());
  EXPECT_EQ(driver->moves, 1);
  EXPECT_NEAR(robot.location().x_mm, 650.5, 1e-12);
  EXPECT_NEAR(robot.flange_in_lab().translation().x(), 650.5, 1e-9);
  robot.set_tool(flange_tool_location());
  EXPECT_EQ(driver->tools, 1);
  // Bad input is refused before the arm is asked to move.
  EXPECT_THROW(robot.move_to(ValLocation::from_degrees(std::nan(""), 0, 0, 0, 0, 0)), InvalidArgument);
  EXPECT_EQ(driver->moves, 1);
}

TEST(RobotState, DumpsAreReadable) {
  RobotConfig robot;
  robot.move_head(HeadAngles::from_degrees(5, -3, 2));
  std::ostringstream out;
  out << robot;
  const std::string s = out.str();
  EXPECT_NE(s.find("simulated"), std::string::npos);
  EXPECT_NE(s.find("X 650.000"), std::string::npos);
  EXPECT_NE(s.find("FLANGE in LAB"), std::string::npos);
  EXPECT_NE(s.find("CamPosL in FLANGE"), std::string::npos);
  EXPECT_NE(s.find("alt 5.0000"), std::string::npos);
}

TEST(RobotState, HeadRejectsNonFiniteAngles) {
  HeadConfig head;
  EXPECT_THROW(head.move(HeadAngles{std::nan(""), 0, 0}), InvalidArgument);
}

}  // namespace
}  // namespace headkit
