// SPDX-License-Identifier: MIT
// The gaze controller alone, on exact sightings of a target moving at a constant velocity
// past a still head: the predictor, which stamps each sighting at its exposure, puts the
// target where it is at the command's instant; the delay-free controller, which stamps it
// on arrival, a visual delay behind. An outlier is left out, a target that jumped is
// taken up again, rates are capped, and nothing not finite comes out. The vestibular
// feed-forward turns the eyes against FLANGE's own motion.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "headkit/aiming.hpp"
#include "headkit/angles.hpp"
#include "headkit/error.hpp"
#include "headkit/vision/gaze_controller.hpp"
#include "seeded_rng.hpp"

namespace headkit::vision {
namespace {

struct Stage {
  HeadGeometry geometry;
  Intrinsics camera;
  HeadAngles head;
  Eigen::Vector3d start, side;
  Stage() {
    const auto l0 = cam_pos<Eye::left>(geometry, HeadAngles{});
    const auto r0 = cam_pos<Eye::right>(geometry, HeadAngles{});
    start = (l0.origin().vector() + r0.origin().vector()) / 2 + l0.axis_z().vector() * 1500;
    side = l0.axis_x().vector();
    head = fixate(geometry, Point<Flange>(start));
  }
  TargetSighting sighting_of(const Eigen::Vector3d& target, double exposure_us) const {
    TargetSighting s;
    s.exposure_host_us = exposure_us;
    s.head_at_exposure = head;
    s.left_px = project(camera, cam_pos<Eye::left>(geometry, head), Point<Flange>(target));
    s.right_px = project(camera, cam_pos<Eye::right>(geometry, head), Point<Flange>(target));
    return s;
  }
};

constexpr double kFrame_us = 1e6 / 30;

TEST(GazeController, ThePredictorPutsTheTargetWhereItIsNowAndTheDelayFreeOneADelayBehind) {
  auto rng = test::make_rng(1804);
  const Stage stage;
  for (int trial = 0; trial < 20; ++trial) {
    const double speed_mm_s = test::uniform(rng, 50, 600);
    const double delay_us = test::uniform(rng, 20e3, 150e3);
    const Eigen::Vector3d velocity = stage.side * speed_mm_s;
    const auto at = [&](double t_us) { return Eigen::Vector3d(stage.start + velocity * (t_us / 1e6)); };
    for (DelayHandling handling : {DelayHandling::predictor, DelayHandling::none}) {
      GazeControllerOptions o;
      o.delay = handling;
      GazeController controller(stage.geometry, stage.camera, stage.camera, o);
      double error_mm = 0;
      for (int k = 0; k < 60; ++k) {
        const double exposure = k * kFrame_us;
        const double now = exposure + delay_us;
        const auto command = controller.on_sighting(stage.sighting_of(at(exposure), exposure), now, stage.head,
                                                    Pose<Lab, Flange>(), FlangeTwist{});
        ASSERT_TRUE(command);
        error_mm = (command->target_lab.vector() - at(command->at_host_us)).norm();
      }
      if (handling == DelayHandling::predictor) {
        EXPECT_LT(error_mm, 1.0) << speed_mm_s << " mm/s, " << delay_us / 1e3 << " ms";
      } else {
        EXPECT_NEAR(error_mm, speed_mm_s * delay_us / 1e6, 0.05 * speed_mm_s * delay_us / 1e6 + 1.0)
            << "a visual delay behind: " << speed_mm_s << " mm/s, " << delay_us / 1e3 << " ms";
      }
    }
  }
}

TEST(GazeController, AnOutlierIsLeftOutAndATargetThatJumpedIsTakenUpAgain) {
  const Stage stage;
  GazeControllerOptions o;
  GazeController controller(stage.geometry, stage.camera, stage.camera, o);
  const auto feed = [&](const Eigen::Vector3d& target, int k) {
    return controller.on_sighting(stage.sighting_of(target, k * kFrame_us), k * kFrame_us + 50e3, stage.head,
                                  Pose<Lab, Flange>(), FlangeTwist{});
  };
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(feed(stage.start, k));
  const Eigen::Vector3d elsewhere = stage.start + stage.side * 600;
  const auto after_one = feed(elsewhere, 20);  // one wrong sighting
  ASSERT_TRUE(after_one);
  EXPECT_LT((after_one->target_lab.vector() - stage.start).norm(), 1.0);
  EXPECT_EQ(after_one->kind, GazeCommand::Kind::pursuit) << "an outlier triggers no saccade (to the old place)";
  ASSERT_TRUE(feed(stage.start, 21));
  // Outliers that do not agree with one another (two wrong places by turns) are never
  // taken for the target.
  const Eigen::Vector3d other = stage.start - stage.side * 600;
  for (int k = 22; k < 30; ++k) {
    const auto c = feed(k % 2 == 0 ? elsewhere : other, k);
    ASSERT_TRUE(c);
    EXPECT_LT((c->target_lab.vector() - stage.start).norm(), 1.0) << "frame " << k;
  }
  ASSERT_TRUE(feed(stage.start, 30));
  // The target really moved: after outliers_to_reacquire sightings there, it is taken up,
  // and the eyes saccade to it.
  std::optional<GazeCommand> last;
  for (int k = 31; k < 31 + o.outliers_to_reacquire; ++k) last = feed(elsewhere, k);
  ASSERT_TRUE(last);
  EXPECT_LT((last->target_lab.vector() - elsewhere).norm(), 1.0);
  EXPECT_EQ(last->kind, GazeCommand::Kind::saccade);
}

// Two ways a left-out outlier could still steer, each of which did before it was mended:
// a wrong stereo match's depth became the depth one-eye sightings are placed at (two of
// those then agreed and took the tracker somewhere wrong), and the same outlier frame
// delivered twice counted as two outliers that agree (a re-acquisition and a saccade).
TEST(GazeController, AnOutliersDepthAndARepeatOfItSteerNothing) {
  const Stage stage;
  const auto lab_of = [](const GazeCommand& c) { return c.target_lab.vector(); };
  {
    GazeController controller(stage.geometry, stage.camera, stage.camera);
    const auto feed = [&](const TargetSighting& s, int k) {
      return controller.on_sighting(s, k * kFrame_us + 50e3, stage.head, Pose<Lab, Flange>(), FlangeTwist{});
    };
    for (int k = 0; k < 20; ++k) ASSERT_TRUE(feed(stage.sighting_of(stage.start, k * kFrame_us), k));
    // A wrong match 2 m further out along the left eye's line of sight.
    const Eigen::Vector3d left_eye = cam_pos<Eye::left>(stage.geometry, stage.head).origin().vector();
    const Eigen::Vector3d far = left_eye +
                                (stage.start - left_eye).normalized() * ((stage.start - left_eye).norm() + 2000);
    ASSERT_TRUE(feed(stage.sighting_of(far, 20 * kFrame_us), 20));
    // Then the right eye loses the ball: the left eye's sightings, placed at the depth.
    for (int k = 21; k < 25; ++k) {
      TargetSighting one_eye = stage.sighting_of(stage.start, k * kFrame_us);
      one_eye.right_px.reset();
      const auto c = feed(one_eye, k);
      ASSERT_TRUE(c);
      EXPECT_LT((lab_of(*c) - stage.start).norm(), 5.0) << "frame " << k << ": placed at the outlier's depth";
    }
  }
  {
    GazeController controller(stage.geometry, stage.camera, stage.camera);
    const auto feed = [&](const TargetSighting& s, double now_us) {
      return controller.on_sighting(s, now_us, stage.head, Pose<Lab, Flange>(), FlangeTwist{});
    };
    for (int k = 0; k < 20; ++k) ASSERT_TRUE(feed(stage.sighting_of(stage.start, k * kFrame_us), k * kFrame_us + 50e3));
    const TargetSighting wrong = stage.sighting_of(stage.start + stage.side * 600, 20 * kFrame_us);
    for (double now_us : {20 * kFrame_us + 50e3, 20 * kFrame_us + 60e3, 21 * kFrame_us + 50e3}) {
      const auto c = feed(wrong, now_us);  // the one frame, again and again
      ASSERT_TRUE(c);
      EXPECT_EQ(c->kind, GazeCommand::Kind::pursuit);
      EXPECT_LT((lab_of(*c) - stage.start).norm(), 1.0);
    }
  }
}

TEST(GazeController, RatesAreCappedAndNothingNotFiniteComesOut) {
  const Stage stage;
  GazeControllerOptions o;
  o.outlier_gate_mm = 1e6;  // let a very fast target through the gate
  o.max_rate_deg_s = 50;
  GazeController controller(stage.geometry, stage.camera, stage.camera, o);
  const double cap = deg_to_rad(o.max_rate_deg_s);
  double fastest = 0;
  for (int k = 0; k < 10; ++k) {
    const Eigen::Vector3d target = stage.start + stage.side * (k * 300.0);  // 9 m/s
    const auto command = controller.on_sighting(stage.sighting_of(target, k * kFrame_us), k * kFrame_us + 50e3,
                                                stage.head, Pose<Lab, Flange>(), FlangeTwist{});
    if (!command) continue;
    for (double r : {command->rates.alt_rad_s, command->rates.az_left_rad_s, command->rates.az_right_rad_s}) {
      EXPECT_LE(std::abs(r), cap + 1e-12);
      fastest = std::max(fastest, std::abs(r));
    }
  }
  EXPECT_GT(fastest, 0.99 * cap) << "the cap must have been reached for this to test it";

  GazeController fresh(stage.geometry, stage.camera, stage.camera);
  TargetSighting bad = stage.sighting_of(stage.start, 0);
  bad.left_px = Pixel(NAN, 10);
  bad.right_px = Pixel(10, INFINITY);
  EXPECT_FALSE(fresh.on_sighting(bad, 50e3, stage.head, Pose<Lab, Flange>(), FlangeTwist{}));
  bad.left_px.reset();
  bad.right_px.reset();
  EXPECT_FALSE(fresh.on_sighting(bad, 50e3, stage.head, Pose<Lab, Flange>(), FlangeTwist{}));
}

TEST(GazeController, BadOptionsAreRefusedNamingTheValue) {
  GazeControllerOptions o;
  o.alpha = 0;
  try {
    GazeController c(HeadGeometry{}, Intrinsics{}, Intrinsics{}, o);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("alpha"), std::string::npos) << e.what();
  }
  o = {};
  o.max_rate_deg_s = -1;
  EXPECT_THROW(GazeController(HeadGeometry{}, Intrinsics{}, Intrinsics{}, o), InvalidArgument);
}

// The vestibulo-ocular feed-forward: a target still in LAB while FLANGE moves. The
// command fixates it from where FLANGE will be at the command's instant, and its rates are
// what keeps it fixated as FLANGE goes on moving: checked against the derivative of
// fixate() itself, by differences, over random twists. Off, the rates are the target's
// own (none).
TEST(GazeController, TheVestibularFeedForwardTurnsTheEyesAgainstFlangesOwnMotion) {
  auto rng = test::make_rng(1805);
  const Stage stage;
  for (int trial = 0; trial < 40; ++trial) {
    FlangeTwist twist;
    twist.linear_mm_s = Eigen::Vector3d(test::uniform(rng, -300, 300), test::uniform(rng, -300, 300),
                                        test::uniform(rng, -300, 300));
    twist.angular_rad_s = Eigen::Vector3d(test::uniform(rng, -1, 1), test::uniform(rng, -1, 1),
                                          test::uniform(rng, -1, 1));
    // FLANGE in LAB along the constant twist from a random pose at t = 0 (the frame's
    // exposure): turning about its origin at the LAB angular velocity, so R(t) =
    // exp(w t) R0. From the identity a FLANGE-frame convention would pass as well.
    const Eigen::Matrix3d r0 =
        Eigen::AngleAxisd(test::uniform(rng, 0.3, 1.2),
                          Eigen::Vector3d(test::uniform(rng, -1, 1), test::uniform(rng, -1, 1), 1).normalized())
            .toRotationMatrix();
    const Eigen::Vector3d o0(test::uniform(rng, -200, 200), test::uniform(rng, -200, 200),
                             test::uniform(rng, -200, 200));
    const auto flange_at = [&, r0, o0](double t_s) {
      const Eigen::Vector3d turn = twist.angular_rad_s * t_s;
      const Eigen::Matrix3d r = turn.norm() > 0 ? Eigen::AngleAxisd(turn.norm(), turn.normalized()).toRotationMatrix()
                                                : Eigen::Matrix3d::Identity();
      return Pose<Lab, Flange>(RigidTransform(r * r0, o0 + twist.linear_mm_s * t_s));
    };
    // The target ahead of the eyes as FLANGE is at t = 0.
    const Point<Lab> target = flange_at(0) * Point<Flange>(stage.start);
    for (bool vestibular : {true, false}) {
      GazeControllerOptions o;
      o.vestibular = vestibular;
      GazeController controller(stage.geometry, stage.camera, stage.camera, o);
      TargetSighting s = stage.sighting_of(stage.start, 0);  // the FLANGE-frame point: as seen at t = 0
      s.flange_at_exposure = flange_at(0);
      const double now_s = 0.05;
      const auto command = controller.on_sighting(s, now_s * 1e6, stage.head, flange_at(now_s), twist);
      ASSERT_TRUE(command);
      EXPECT_LT((command->target_lab - target).norm(), 1e-6) << "a still target";
      const double then_s = now_s + o.lead_s;
      const Pose<Lab, Flange> flange_then = vestibular ? flange_at(then_s) : flange_at(now_s);
      const HeadAngles want = fixate(stage.geometry, flange_then.inverse() * target);
      EXPECT_NEAR(command->angles.alt_rad, want.alt_rad, 1e-6);
      EXPECT_NEAR(command->angles.az_left_rad, want.az_left_rad, 1e-6);
      EXPECT_NEAR(command->angles.az_right_rad, want.az_right_rad, 1e-6);
      const double h = 1e-4;
      const HeadAngles a = fixate(stage.geometry, flange_at(then_s - h).inverse() * target);
      const HeadAngles b = fixate(stage.geometry, flange_at(then_s + h).inverse() * target);
      const double tolerance = 1e-4 + 1e-3 * twist.angular_rad_s.norm();
      EXPECT_NEAR(command->rates.alt_rad_s, vestibular ? (b.alt_rad - a.alt_rad) / (2 * h) : 0, tolerance);
      EXPECT_NEAR(command->rates.az_left_rad_s, vestibular ? (b.az_left_rad - a.az_left_rad) / (2 * h) : 0, tolerance);
      EXPECT_NEAR(command->rates.az_right_rad_s, vestibular ? (b.az_right_rad - a.az_right_rad) / (2 * h) : 0,
                  tolerance);
    }
  }
}

}  // namespace
}  // namespace headkit::vision
