// SPDX-License-Identifier: MIT
// The orbit's plan (arm/orbit.hpp) and MOVES with TOOL a remote point (arm_motion.hpp):
// over random points, radii, turns and sides, FLANGE starts facing the point at the radius,
// TOOL's origin is the point at both ends, and the arm's path keeps TOOL's origin on it
// and FLANGE on the arc, facing it, all the way.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "headkit/angles.hpp"
#include "headkit/arm/arm_motion.hpp"
#include "headkit/arm/orbit.hpp"
#include "headkit/error.hpp"
#include "headkit/puma_ik.hpp"
#include "headkit/val_location.hpp"
#include "seeded_rng.hpp"

namespace headkit {
namespace {

using arm::OrbitPlan;
using arm::plan_orbit;

double facing_error_rad(const Pose<Lab, Flange>& f, const Eigen::Vector3d& point) {
  // atan2 of the cross and dot products: acos loses half the digits near 0.
  const Eigen::Vector3d to_point = (point - f.translation()).normalized(), z = f.rotation().col(2);
  return std::atan2(z.cross(to_point).norm(), z.dot(to_point));
}

Pose<Lab, Flange> flange_at_init() { return t6_from_joints(PumaParameters::puma760(), JointAngles{}) * flange_in_t6(); }

TEST(Orbit, ThePlanFacesThePointAtTheRadiusAndPutsToolOnItAtBothEndsOverRandomOrbits) {
  auto rng = test::make_rng(0x0b17);
  for (int i = 0; i < 2000; ++i) {
    const Point<Lab> point(test::uniform(rng, -1500, 1500), test::uniform(rng, -1500, 1500),
                           test::uniform(rng, 0, 1500));
    const double radius = test::uniform(rng, 50, 1500), turn = deg_to_rad(test::uniform(rng, -179.9, 179.9));
    const Pose<Lab, Flange> now(RigidTransform(
        Eigen::Matrix3d::Identity(), Eigen::Vector3d(test::uniform(rng, -2000, 2000), test::uniform(rng, -2000, 2000),
                                                     test::uniform(rng, -500, 2000))));
    const OrbitPlan p = plan_orbit(point, radius, turn, now);
    for (double s : {0.0, 0.3, 1.0}) {
      const Pose<Lab, Flange> f = p.flange_at(s);
      ASSERT_NEAR((f.translation() - point.vector()).norm(), radius, 1e-9 * radius) << i;
      ASSERT_NEAR(f.translation().z(), point.z(), 1e-9) << i;  // level with it
      ASSERT_LT(facing_error_rad(f, point.vector()), 1e-9) << i;
      ASSERT_NEAR(f.rotation().col(1).z(), -1.0, 1e-12) << i;  // Y down: the image upright
    }
    // The start is on the side FLANGE is now on.
    Eigen::Vector3d now_side = now.translation() - point.vector(),
                    start_side = p.start_flange.translation() - point.vector();
    now_side.z() = start_side.z() = 0;
    ASSERT_GT(now_side.normalized().dot(start_side.normalized()), 1 - 1e-9) << i;
    // TOOL's origin is the point (to VAL's 0.01 mm) at the start and the goal, its axes FLANGE's.
    for (const ValLocation& at : {p.start, p.goal}) {
      ASSERT_LT((tool_in_lab(at).translation() - point.vector()).norm(), 1e-6) << i;
    }
    const Pose<Lab, T6> t6_goal = t6_in_lab(tool_in_lab(p.goal), p.remote_tool);
    const Pose<Lab, Flange> flange_goal = t6_goal * flange_in_t6();
    ASSERT_LT((flange_goal.translation() - p.flange_at(1).translation()).norm(), 1e-6 * radius) << i;
    const Pose<Lab, Flange> flange_start = t6_in_lab(tool_in_lab(p.start), p.remote_tool) * flange_in_t6();
    ASSERT_LT((flange_start.translation() - p.start_flange.translation()).norm(), 1e-6 * radius) << i;
    // With NULLTOOL, the start's location is the same FLANGE.
    const Pose<Lab, Flange> null_start = flange_in_lab(p.start_with_null_tool, null_tool());
    ASSERT_LT((null_start.translation() - p.start_flange.translation()).norm(), 1e-6) << i;
  }
}

TEST(Orbit, AStraightMoveWithToolOnThePointOrbitsItAllTheWay) {
  // VAL's MOVES keeps TOOL on its line: with TOOL the point and only its orientation
  // changing, T6 and FLANGE sweep the arc about it (T6 on a straight line would cut the
  // chord, 1 - cos 10 deg = 15 mm inside at 1 m).
  const PumaParameters puma = PumaParameters::puma760();
  const Point<Lab> point(650, 1190, 975);
  const OrbitPlan p = plan_orbit(point, 1000, deg_to_rad(20), flange_at_init());
  const Pose<Lab, T6> start_t6(p.start_flange.transform() * flange_in_t6().transform().inverse());
  const JointAngles start = nearest_solution(puma, start_t6, JointAngles{}).joints;
  const Pose<Lab, T6> goal_t6 = t6_in_lab(tool_in_lab(p.goal), p.remote_tool);
  const auto m = arm::ArmMotion::straight_move(puma, start, goal_t6, arm::ArmSpeedLimits::puma760(), 1, p.remote_tool);
  ASSERT_GT(m.duration_s(), 0);
  double worst_off_point_mm = 0, worst_facing_rad = 0, worst_off_arc_mm = 0;
  for (double t = 0; t <= m.duration_s(); t += m.duration_s() / 200) {
    const Pose<Lab, T6> t6 = m.t6_at(t);
    const Pose<Lab, Flange> f = t6 * flange_in_t6();
    worst_off_point_mm = std::max(worst_off_point_mm, ((t6 * p.remote_tool).translation() - point.vector()).norm());
    worst_facing_rad = std::max(worst_facing_rad, facing_error_rad(f, point.vector()));
    worst_off_arc_mm = std::max(worst_off_arc_mm, std::abs((f.translation() - point.vector()).norm() - 1000));
  }
  // Between the 401 points the joints are solved at, the path is the IK of the line itself.
  EXPECT_LT(worst_off_point_mm, 1e-6);
  EXPECT_LT(worst_facing_rad, 1e-9);
  EXPECT_LT(worst_off_arc_mm, 1e-6);
  const Pose<Lab, Flange> end = m.t6_at(m.duration_s()) * flange_in_t6();
  EXPECT_LT((end.translation() - p.flange_at(1).translation()).norm(), 1e-6);
}

TEST(Orbit, BadArgumentsAreRefusedNamingWhat) {
  const Point<Lab> point(650, 1190, 975);
  const auto refused = [&](double radius, double turn_deg, const Pose<Lab, Flange>& now, const std::string& word) {
    try {
      plan_orbit(point, radius, deg_to_rad(turn_deg), now);
      ADD_FAILURE() << "taken: radius " << radius << ", turn " << turn_deg;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  refused(0, 20, flange_at_init(), "radius");
  refused(-5, 20, flange_at_init(), "radius");
  refused(std::nan(""), 20, flange_at_init(), "radius");
  refused(1000, 181, flange_at_init(), "turn");
  refused(1000, 180, flange_at_init(), "turn");  // half a turn: either way round
  refused(1000, -180, flange_at_init(), "turn");
  refused(1000, std::nan(""), flange_at_init(), "turn");
  refused(1000, 20, Pose<Lab, Flange>(RigidTransform(Eigen::Matrix3d::Identity(), Eigen::Vector3d(650, 1190, 2000))),
          "above or below");
}

}  // namespace
}  // namespace headkit
