// SPDX-License-Identifier: MIT
// The gaze controller alone, on exact sightings of a target moving at a constant velocity
// past a still head: the predictor, which stamps each sighting at its exposure, puts the
// target where it is at the command's instant; the delay-free controller, which stamps it
// on arrival, a visual delay behind. An outlier is left out, a target that jumped is
// taken up again, rates are capped, and nothing not finite comes out.
#include <gtest/gtest.h>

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
                                                    Pose<Lab, Flange>());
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
                                  Pose<Lab, Flange>());
  };
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(feed(stage.start, k));
  const Eigen::Vector3d elsewhere = stage.start + stage.side * 600;
  const auto after_one = feed(elsewhere, 20);  // one wrong sighting
  ASSERT_TRUE(after_one);
  EXPECT_LT((after_one->target_lab.vector() - stage.start).norm(), 1.0);
  ASSERT_TRUE(feed(stage.start, 21));
  // The target really moved: after outliers_to_reacquire sightings there, it is taken up.
  std::optional<GazeCommand> last;
  for (int k = 22; k < 22 + o.outliers_to_reacquire; ++k) last = feed(elsewhere, k);
  ASSERT_TRUE(last);
  EXPECT_LT((last->target_lab.vector() - elsewhere).norm(), 1.0);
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
                                                stage.head, Pose<Lab, Flange>());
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
  EXPECT_FALSE(fresh.on_sighting(bad, 50e3, stage.head, Pose<Lab, Flange>()));
  bad.left_px.reset();
  bad.right_px.reset();
  EXPECT_FALSE(fresh.on_sighting(bad, 50e3, stage.head, Pose<Lab, Flange>()));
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

}  // namespace
}  // namespace headkit::vision
