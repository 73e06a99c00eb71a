// SPDX-License-Identifier: MIT
// The visual loop in a test's own time (a virtual head, tests/vision/virtual_head.hpp,
// rendered by the simulated cameras): pursuit of a ball circling the head at 10, 20 and
// 40 deg/s with 50 and 100 ms of visual delay, with the predictor and without. With the
// predictor the retinal error stays bounded at every speed and delay; without it the loop
// that is steady with no delay oscillates and grows once the delay is there. Vergence
// holds the ball's depth; a saccade reaches a target that jumped.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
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
  // FLANGE swaying (0: still): its peak rate about an axis between up and sideways, and
  // 150 mm/s of sway sideways, at 0.5 Hz; the ball then stands still ahead.
  double sway_deg_s = 0;
  bool vestibular = true;
  // The ball, still ahead, jumps this far sideways (about the eyes) at jump_at_s (0: no jump).
  double jump_deg = 0;
  double jump_at_s = 1.5;
};

struct Outcome {
  GazeLoopFigures figures;
  double early_rms_px = 0;      // the first 0.3 s, before the figures' window: where it started
  double vergence_rms_deg = 0;  // the eyes' vergence against the ball's, after settling
  // Where the eyes' optical axes actually meet (the head's angles at each exposure),
  // median distance from the eyes' midpoint, against the ball's: the depth vergence implies.
  double depth_from_vergence_mm = 0;
  double ball_depth_mm = 0;
  // A jump: from the exposure of the first frame that shows the ball where it jumped to,
  // until the saccade was commanded, and until a frame exposed with both eyes within 2 px.
  double saccade_command_ms = NAN;
  double saccade_landed_ms = NAN;
};

struct Stage {
  HeadGeometry geometry;
  Intrinsics camera;
  Point<Lab> eyes_mid;
  Eigen::Vector3d ahead, up, side;
  Stage() {
    const auto l0 = cam_pos<Eye::left>(geometry, HeadAngles{});
    const auto r0 = cam_pos<Eye::right>(geometry, HeadAngles{});
    eyes_mid = Point<Lab>((l0.origin().vector() + r0.origin().vector()) / 2);
    ahead = l0.axis_z().vector();
    up = -l0.axis_y().vector();
    side = up.cross(ahead).normalized();
  }
  Scene scene() const {
    Scene s;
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
  FlangeAt flange(const Scenario& sc) const {
    if (sc.sway_deg_s == 0) return fixed_flange(Pose<Lab, Flange>::identity());
    device::SwayMotion sway;  // about FLANGE at LAB's origin
    sway.direction = side;
    sway.peak_speed_mm_s = 150;
    sway.axis = (up + 0.5 * side).normalized();
    sway.peak_rate_rad_s = deg_to_rad(sc.sway_deg_s);
    sway.frequency_hz = 0.5;
    return swaying_flange(sway, 0);
  }
};

Outcome run(const Scenario& sc) {
  const Stage stage;
  const Point<Lab> ahead = stage.eyes_mid + stage.ahead * 1500;
  // The ball circles the eyes' midpoint 1.5 m out, crossing straight ahead half-way; or
  // stands still ahead, or jumps.
  const Point<Lab> start = stage.eyes_mid +
                           Eigen::AngleAxisd(deg_to_rad(-sc.speed_deg_s * sc.duration_s / 2), stage.up) *
                               (stage.ahead * 1500);
  const Point<Lab> jumped_to = stage.eyes_mid +
                               Eigen::AngleAxisd(deg_to_rad(sc.jump_deg), stage.up) * (stage.ahead * 1500);
  const BallPath path = sc.jump_deg != 0 ? jumping(ahead, jumped_to, sc.jump_at_s)
                                         : circling(stage.eyes_mid, stage.up, start, sc.speed_deg_s);
  Scene scene = stage.scene();
  scene.balls.push_back({"ball", path, 25, 240});
  const FlangeAt flange = stage.flange(sc);
  VirtualHead head(fixate(stage.geometry, flange(0).inverse() * path(0)), flange);
  SimulatedCameras cameras(
      scene, stage.geometry, stage.camera, stage.camera, [&head](double t) { return head.track().at(t); }, flange,
      stage.cameras(sc.delay_ms), head.clock());
  GazeControllerOptions o;
  o.delay = sc.handling;
  o.vestibular = sc.vestibular;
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
  const VergenceFigures vergence = vergence_of(
      result.samples, stage.geometry, stage.camera, stage.camera,
      [&](double sample_us) { return cameras.ball_at(0, sample_us + result.start_host_us); }, loop.settle_s);
  out.vergence_rms_deg = vergence.rms_deg;
  out.depth_from_vergence_mm = vergence.axes_meet_at_mm;
  out.ball_depth_mm = vergence.target_at_mm;
  if (sc.jump_deg != 0) {
    const SaccadeLatency l = saccade_latency_of(result.samples,
                                                1e6 * sc.jump_at_s + cameras.start_host_us() - result.start_host_us,
                                                stage.camera, stage.camera);
    out.saccade_command_ms = l.commanded_ms;
    out.saccade_landed_ms = l.on_target_ms;
  }
  return out;
}

void print(const Scenario& sc, const Outcome& o) {
  const GazeLoopFigures& f = o.figures;
  std::printf(
      "%-10s %4.0f deg/s %4.0f ms%s: retinal RMS %7.2f px worst %7.2f px (halves %6.2f -> %6.2f) lost %2d/%2d "
      "saccades %d; vergence RMS %.3f deg, axes meet at %.0f mm (ball %.0f mm)\n",
      delay_handling_name(sc.handling), sc.speed_deg_s, sc.delay_ms,
      sc.sway_deg_s != 0 ? (sc.vestibular ? " sway+VOR" : " sway, no VOR") : "", f.rms_px, f.worst_px,
      f.first_half_rms_px, f.second_half_rms_px, f.lost_frames, f.frames, f.saccades, o.vergence_rms_deg,
      o.depth_from_vergence_mm, o.ball_depth_mm);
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
      EXPECT_NEAR(o.depth_from_vergence_mm, o.ball_depth_mm, 100);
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

// The vestibulo-ocular behaviour: the ball stands still and FLANGE sways under the head
// (up to 40 deg/s and 150 mm/s). With FLANGE's twist fed forward through the gaze
// Jacobian, the eyes turn against the sway before any image shows it; with vision alone
// (the predictor still on) they are a visual delay late, every swing.
TEST(GazeLoop, TheVestibularFeedForwardHoldsAStillBallWhileFlangeSways) {
  for (double delay : {50.0, 100.0}) {
    Scenario with{0, delay, DelayHandling::predictor};
    with.sway_deg_s = 40;
    Scenario without = with;
    without.vestibular = false;
    const Outcome a = run(with), b = run(without);
    print(with, a);
    print(without, b);
    EXPECT_EQ(a.figures.lost_frames, 0) << delay << " ms";
    EXPECT_LT(a.figures.rms_px, 3.0) << delay << " ms";
    EXPECT_GT(b.figures.rms_px, 3 * a.figures.rms_px) << delay << " ms";
    EXPECT_LT(a.vergence_rms_deg, 0.3);
  }
}

// A saccade to a ball that jumped 15 deg sideways: the latency from the exposure of the
// first frame that shows it there until the saccade is commanded, and until a frame is
// exposed with both eyes on it. The command waits for the visual delay and for a second
// frame that agrees (one frame alone is an outlier: GazeControllerOptions). With the
// predictor the eyes land and stay; the delay-free controller places the frames still
// exposed during the saccade with the head's angles after it, and goes on jumping about.
TEST(GazeLoop, ASaccadeReachesAJumpedBallAVisualDelayAndAFrameAfterTheFrameThatShowsIt) {
  const double frame_ms = 1e3 / 30;
  for (double delay : {50.0, 100.0}) {
    double predictor_after_rms_px = 0;
    for (DelayHandling handling : {DelayHandling::predictor, DelayHandling::none}) {
      Scenario sc{0, delay, handling};
      sc.jump_deg = 15;
      const Outcome o = run(sc);
      print(sc, o);
      std::printf(
          "  saccade: commanded %.0f ms, eyes on the ball in the frame exposed %.0f ms after the first that "
          "showed it\n",
          o.saccade_command_ms, o.saccade_landed_ms);
      ASSERT_FALSE(std::isnan(o.saccade_command_ms)) << "no saccade after the jump";
      EXPECT_GE(o.saccade_command_ms, delay + frame_ms - 5);
      EXPECT_LT(o.saccade_command_ms, delay + 2 * frame_ms + 5);
      if (handling == DelayHandling::predictor) {
        ASSERT_FALSE(std::isnan(o.saccade_landed_ms)) << "the eyes never landed on it";
        EXPECT_LT(o.saccade_landed_ms, delay + frame_ms + 200);
        EXPECT_EQ(o.figures.saccades, 1);
        predictor_after_rms_px = o.figures.second_half_rms_px;
        EXPECT_LT(predictor_after_rms_px, 5.0) << "on the ball after the saccade";
      } else {
        EXPECT_GT(o.figures.second_half_rms_px, 10 * predictor_after_rms_px) << delay << " ms";
      }
    }
  }
}

// saccade_latency_of on a made-up record: the frame that shows the target is the first
// exposed at or after it appeared; the eyes are on it only with both eyes within on_px.
TEST(GazeLoop, SaccadeLatencyCountsFromTheFrameThatShowsTheTarget) {
  const Intrinsics camera;
  const Pixel centre(camera.centre_x_px, camera.centre_y_px), off = centre + Pixel(40, 0);
  std::vector<RetinalSample> samples;
  for (int k = 0; k < 12; ++k) {
    RetinalSample s;
    s.exposure_host_us = k * 10e3;
    s.handled_host_us = s.exposure_host_us + 50e3;
    s.commanded = true;
    s.kind = k == 4 ? GazeCommand::Kind::saccade : GazeCommand::Kind::pursuit;
    s.left_px = k >= 8 ? centre + Pixel(1, 1) : off;
    s.right_px = k >= 9 ? centre : off;  // the right eye lands a frame later
    samples.push_back(s);
  }
  const SaccadeLatency l = saccade_latency_of(samples, 25e3, camera, camera);  // frame 3 shows it
  EXPECT_DOUBLE_EQ(l.commanded_ms, (4 * 10e3 + 50e3 - 30e3) / 1e3);
  EXPECT_DOUBLE_EQ(l.on_target_ms, (9 - 3) * 10.0);
  EXPECT_TRUE(std::isnan(saccade_latency_of(samples, 200e3, camera, camera).commanded_ms)) << "no frame showed it";
  for (RetinalSample& s : samples) s.kind = GazeCommand::Kind::pursuit;
  const SaccadeLatency none = saccade_latency_of(samples, 25e3, camera, camera);
  EXPECT_TRUE(std::isnan(none.commanded_ms));
  EXPECT_TRUE(std::isnan(none.on_target_ms));
}

// vergence_of on made-up samples: eyes that fixate the target exactly have no vergence
// error and their axes meet at its distance; eyes converged 0.5 deg too far inward meet
// nearer, by about what the geometry says.
TEST(GazeLoop, VergenceFiguresComeFromTheHeadsAnglesAgainstTheTarget) {
  const Stage stage;
  const Intrinsics camera;
  for (double depth_mm : {600.0, 1500.0, 4000.0}) {
    const Point<Lab> target = stage.eyes_mid + stage.ahead * depth_mm;
    const HeadAngles exact = fixate(stage.geometry, Point<Flange>(target.vector()));
    std::vector<RetinalSample> samples(5);
    for (std::size_t k = 0; k < samples.size(); ++k) {
      samples[k].exposure_host_us = 1e6 + 1e4 * static_cast<double>(k);
      samples[k].head_at_exposure = exact;
    }
    const auto at = [&](double) { return target; };
    const VergenceFigures f = vergence_of(samples, stage.geometry, camera, camera, at, 0.5);
    EXPECT_EQ(f.samples, 5);
    EXPECT_NEAR(f.rms_deg, 0, 1e-9);
    EXPECT_NEAR(f.axes_meet_at_mm, f.target_at_mm, 1e-3 * depth_mm);
    EXPECT_NEAR(f.target_at_mm, depth_mm, 0.01 * depth_mm) << "from the eyes' midpoint as the angles put it";
    // Converged 0.5 deg further: the axes meet nearer than the target.
    HeadAngles crossed = exact;
    crossed.az_left_rad += deg_to_rad(0.25) * (exact.az_left_rad > exact.az_right_rad ? 1 : -1);
    crossed.az_right_rad -= deg_to_rad(0.25) * (exact.az_left_rad > exact.az_right_rad ? 1 : -1);
    for (RetinalSample& s : samples) s.head_at_exposure = crossed;
    const VergenceFigures g = vergence_of(samples, stage.geometry, camera, camera, at, 0.5);
    EXPECT_NEAR(g.rms_deg, 0.5, 1e-9);
    EXPECT_LT(g.axes_meet_at_mm, g.target_at_mm - 0.01 * depth_mm);
    // The settle time leaves samples out.
    EXPECT_EQ(vergence_of(samples, stage.geometry, camera, camera, at, 1.02).samples, 3);
  }
}

}  // namespace
}  // namespace headkit::vision
