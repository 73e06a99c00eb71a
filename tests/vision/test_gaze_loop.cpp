// SPDX-License-Identifier: MIT
// The visual loop in a test's own time (a virtual head, tests/vision/virtual_head.hpp,
// rendered by the simulated cameras): pursuit of a ball circling the head at 10, 20 and
// 40 deg/s with 50 and 100 ms of visual delay, with the predictor and without. With the
// predictor the retinal error stays bounded at every speed and delay; without it the loop
// that is steady with no delay oscillates and grows once the delay is there. Vergence
// holds the ball's depth; a saccade reaches a target that jumped.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>

#include "headkit/aiming.hpp"
#include "headkit/angles.hpp"
#include "headkit/vision/gaze_loop.hpp"
#include "virtual_head.hpp"

namespace headkit::vision {
namespace {

using test_support::VirtualHead;

struct Scenario {
  double speed_deg_s = 20;
  double delay_ms = 50;  // visual: exposure / 2 + transport
  DelayHandling handling = DelayHandling::predictor;
  double duration_s = 3.0;
};

struct Outcome {
  GazeLoopFigures figures;
  double early_rms_px = 0;      // the first 0.3 s, before the figures' window: where it started
  double vergence_rms_deg = 0;  // the eyes' vergence against the ball's, after settling
  double depth_from_vergence_mm = 0;
};

struct Stage {
  HeadGeometry geometry;
  Intrinsics camera;
  Point<Lab> eyes_mid;
  Eigen::Vector3d ahead, up;
  Stage() {
    const auto l0 = cam_pos<Eye::left>(geometry, HeadAngles{});
    const auto r0 = cam_pos<Eye::right>(geometry, HeadAngles{});
    eyes_mid = Point<Lab>((l0.origin().vector() + r0.origin().vector()) / 2);
    ahead = l0.axis_z().vector();
    up = -l0.axis_y().vector();
  }
  Scene scene() const {
    Scene s;
    const Eigen::Vector3d side = up.cross(ahead).normalized();
    s.planes.emplace_back(eyes_mid + ahead * 3000, side, -up, 6.0, 11, 105, 50);
    return s;
  }
  SimulatedCameraOptions cameras(double delay_ms) const {
    SimulatedCameraOptions o;
    o.frame_hz = 30;
    o.exposure_s = 0.004;
    o.transport_delay_s = std::max(delay_ms / 1e3 - o.exposure_s / 2, 0.0);
    return o;
  }
};

Outcome run(const Scenario& sc) {
  const Stage stage;
  // The ball circles the eyes' midpoint 1.5 m out, crossing straight ahead half-way.
  const Point<Lab> start = stage.eyes_mid +
                           Eigen::AngleAxisd(deg_to_rad(-sc.speed_deg_s * sc.duration_s / 2), stage.up) *
                               (stage.ahead * 1500);
  const BallPath path = circling(stage.eyes_mid, stage.up, start, sc.speed_deg_s);
  Scene scene = stage.scene();
  scene.balls.push_back({"ball", path, 25, 240});
  VirtualHead head(fixate(stage.geometry, Point<Flange>(start.vector())));
  SimulatedCameras cameras(
      scene, stage.geometry, stage.camera, stage.camera, [&head](double t) { return head.track().at(t); },
      fixed_flange(Pose<Lab, Flange>()), stage.cameras(sc.delay_ms), head.clock());
  GazeControllerOptions o;
  o.delay = sc.handling;
  GazeController controller(stage.geometry, stage.camera, stage.camera, o);
  GazeLoopOptions loop;
  loop.duration_s = sc.duration_s;
  const GazeLoopRun result = run_gaze_loop(cameras, head, controller, loop);
  Outcome out;
  out.figures = result.figures;
  std::vector<RetinalSample> early;
  for (const RetinalSample& s : result.samples) {
    if (s.exposure_host_us < 0.3e6) early.push_back(s);
  }
  out.early_rms_px = figures_of(early, stage.camera, stage.camera, 0).rms_px;
  double sum2 = 0;
  int n = 0;
  for (const RetinalSample& s : result.samples) {
    if (s.exposure_host_us < 1e6 * loop.settle_s) continue;
    const double t = s.exposure_host_us + cameras.start_host_us();
    const auto h = head.track().at(t);
    if (!h) continue;
    const HeadAngles want = fixate(stage.geometry, Point<Flange>(cameras.ball_at(0, t).vector()));
    const double e = (h->az_left_rad - h->az_right_rad) - (want.az_left_rad - want.az_right_rad);
    sum2 += e * e;
    ++n;
  }
  out.vergence_rms_deg = n > 0 ? rad_to_deg(std::sqrt(sum2 / n)) : NAN;
  out.depth_from_vergence_mm = result.figures.median_depth_mm;
  return out;
}

void print(const Scenario& sc, const Outcome& o) {
  const GazeLoopFigures& f = o.figures;
  std::printf(
      "%-10s %4.0f deg/s %4.0f ms: retinal RMS %7.2f px worst %7.2f px (halves %6.2f -> %6.2f) lost %2d/%2d "
      "saccades %d; vergence RMS %.3f deg, depth %.0f mm\n",
      delay_handling_name(sc.handling), sc.speed_deg_s, sc.delay_ms, f.rms_px, f.worst_px, f.first_half_rms_px,
      f.second_half_rms_px, f.lost_frames, f.frames, f.saccades, o.vergence_rms_deg, o.depth_from_vergence_mm);
}

TEST(GazeLoop, WithThePredictorPursuitStaysOnTheBallAtEverySpeedAndDelay) {
  for (double delay : {50.0, 100.0}) {
    for (double speed : {10.0, 20.0, 40.0}) {
      const Scenario sc{speed, delay, DelayHandling::predictor};
      const Outcome o = run(sc);
      print(sc, o);
      EXPECT_EQ(o.figures.lost_frames, 0) << speed << " deg/s, " << delay << " ms";
      EXPECT_LT(o.figures.rms_px, 6.0) << speed << " deg/s, " << delay << " ms";
      EXPECT_LT(o.figures.worst_px, 20.0) << speed << " deg/s, " << delay << " ms";
      EXPECT_LT(o.vergence_rms_deg, 0.3);
      EXPECT_NEAR(o.depth_from_vergence_mm, 1500, 100);
    }
  }
}

TEST(GazeLoop, WithoutThePredictorTheLoopSteadyWithNoDelayRingsAt50msAndDivergesAt100ms) {
  const Scenario steady{20, 2, DelayHandling::none};
  const Outcome calm = run(steady);
  print(steady, calm);
  EXPECT_EQ(calm.figures.lost_frames, 0);
  EXPECT_LT(calm.figures.rms_px, 1.0) << "the delay-free controller is fine without delay";
  // 50 ms (1.5 frames at 30 Hz): it overshoots and rings, several times the predictor's error.
  const Outcome ringing = run({20, 50, DelayHandling::none});
  print({20, 50, DelayHandling::none}, ringing);
  const Outcome predicted50 = run({20, 50, DelayHandling::predictor});
  EXPECT_GT(ringing.figures.rms_px, 4 * predicted50.figures.rms_px);
  EXPECT_GT(ringing.figures.worst_px, 8 * predicted50.figures.worst_px);
  // 100 ms (3 frames): each correction is applied again for three frames; the swings grow
  // until the ball leaves the retina. It started on the ball.
  const Outcome diverging = run({20, 100, DelayHandling::none});
  print({20, 100, DelayHandling::none}, diverging);
  std::printf("  its first 0.3 s: retinal RMS %.2f px\n", diverging.early_rms_px);
  EXPECT_LT(diverging.early_rms_px, 60.0) << "it starts on the ball";
  EXPECT_GT(diverging.figures.lost_frames, diverging.figures.frames / 4);
  EXPECT_GT(diverging.figures.rms_px, 4 * diverging.early_rms_px);
  EXPECT_GT(diverging.figures.rms_px, 50.0);
}

}  // namespace
}  // namespace headkit::vision
