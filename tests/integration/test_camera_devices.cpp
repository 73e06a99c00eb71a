// SPDX-License-Identifier: MIT
// The simulated cameras on headkit-sim and the QEMU head: rendered from the head's own
// telemetry on the session's clock. With the head fixating a ball, the ball is imaged at
// both principal points; after a saccade of the left eye by 2 deg it has moved across the
// left image by what the camera model says, and not in the right; each frame is stamped
// on the telemetry's clock.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "board_clock.hpp"
#include "head_device_fixture.hpp"
#include "headkit/aiming.hpp"
#include "headkit/angles.hpp"
#include "headkit/vision/blob_detector.hpp"
#include "headkit/vision/gaze_loop.hpp"
#include "headkit/vision/simulated_cameras.hpp"

namespace headkit::device {
namespace {

using vision::SimulatedCameras;

class CamerasOnTheHead : public HeadDevice {};

TEST_P(CamerasOnTheHead, TheEyesSeeTheBallTheHeadFixatesAndItMovesAsTheEyeTurns) {
  auto head = connect();
  head->enable();
  const HeadGeometry geometry;
  const Intrinsics camera;
  const Pose<Lab, Flange> flange = Pose<Lab, Flange>::identity();
  double after_us = 0;
  // A ball 1.5 m out along the left eye's axis at zero angles, fixated by both eyes.
  const auto left_at_zero = cam_pos<Eye::left>(geometry, HeadAngles{});
  const Point<Lab> ball = flange * (left_at_zero * Point<frame::CamPos<Eye::left>>(0, 0, 1500));
  const HeadAngles aim = fixate(geometry, flange.inverse() * ball);
  head->move_to(degrees_of(aim));
  head->wait_settled(0.02);
  after_us = static_cast<double>(head->session().host_time_us());

  vision::Scene scene = vision::Scene::room_ahead_of(ball, 1500);  // a wall 1.5 m behind the ball
  scene.planes.pop_back();                                         // the wall only
  scene.balls.push_back({"ball", vision::fixed_at(ball), 20, 240});
  vision::SimulatedCameraOptions options;
  options.frame_hz = 30;
  options.head_state_wait_s = 5;  // a busy host's telemetry may come late: no time bound here
  SimulatedCameras cameras(scene, geometry, camera, camera, vision::head_angles_from(head->head_track()),
                           vision::fixed_flange(flange), options, vision::HostClock::of(head->session()),
                           vision::head_state_can_arrive(head->head_track()));
  // The ball's image in the next frame exposed after `after_us` (host clock).
  const auto centre = [&](Eye eye) {
    auto pair = cameras.next(2.0);
    while (pair->left.exposure_host_us < after_us) pair = cameras.next(2.0);
    const vision::CameraFrame& f = pair->of(eye);
    const auto found = vision::detect_bright_blob(f.image);
    EXPECT_TRUE(found);
    return found ? found->centre_px : Pixel(NAN, NAN);
  };
  for (int i = 0; i < 3; ++i) {
    for (Eye eye : {Eye::left, Eye::right}) {
      const Pixel seen = centre(eye);
      EXPECT_LT((seen - Pixel(camera.centre_x_px, camera.centre_y_px)).norm(), 1.0) << "eye " << static_cast<int>(eye);
    }
  }
  const Pixel right_before = centre(Eye::right);

  HeadAngles turned = aim;
  turned.az_left_rad += deg_to_rad(2.0);
  head->move_to(degrees_of(turned));
  head->wait_settled(0.02);
  after_us = static_cast<double>(head->session().host_time_us());
  // Frames exposed after the move: the ball where the model puts it from the head's angles.
  const Pixel left_after = centre(Eye::left);
  const Pixel expected = project(camera, flange * cam_pos<Eye::left>(geometry, turned), ball);
  std::printf("after a 2 deg saccade of the left eye: ball at (%.2f, %.2f) px, the model (%.2f, %.2f)\n",
              left_after.x(), left_after.y(), expected.x(), expected.y());
  EXPECT_GT((expected - Pixel(camera.centre_x_px, camera.centre_y_px)).norm(), 30.0);
  EXPECT_LT((left_after - expected).norm(), 1.0);
  EXPECT_LT((centre(Eye::right) - right_before).norm(), 0.5) << "the right eye did not move";
}

// The visual loop on the firmware: pursuit of a ball circling the head at 20 deg/s with
// 50 ms of visual delay, by the predictor, from the simulated cameras' images alone.
TEST_P(CamerasOnTheHead, ThePredictorPursuesACirclingBallOnTheFirmware) {
  auto head = connect();
  head->enable();
  const HeadGeometry geometry;
  // 256 x 256 cameras of half the report's focal length (the same field of view): a
  // quarter of the rendering, so that on two cores the QEMU head (one core) and the
  // session's I/O thread are not starved by the renderer.
  Intrinsics camera;
  camera.focal_px /= 2;
  camera.centre_x_px = camera.centre_y_px = 127.5;
  const auto l0 = cam_pos<Eye::left>(geometry, HeadAngles{});
  const auto r0 = cam_pos<Eye::right>(geometry, HeadAngles{});
  const Point<Lab> mid((l0.origin().vector() + r0.origin().vector()) / 2);
  const Eigen::Vector3d ahead = l0.axis_z().vector(), up = -l0.axis_y().vector();
  const double speed_deg_s = 20, duration_s = 3;
  const Point<Lab> start = mid + Eigen::AngleAxisd(deg_to_rad(-speed_deg_s * duration_s / 2), up) * (ahead * 1500);
  head->move_to(degrees_of(fixate(geometry, Point<Flange>(start.vector()))));
  head->wait_settled(0.02);

  vision::Scene scene;
  scene.planes.emplace_back(mid + ahead * 3000, up.cross(ahead).normalized(), -up, 6.0, 11, 105, 50);
  scene.balls.push_back({"ball", vision::circling(mid, up, start, speed_deg_s), 25, 240});
  vision::SimulatedCameraOptions options;
  options.frame_hz = 30;
  options.width_px = options.height_px = 256;
  options.transport_delay_s = 0.048;  // + half the 4 ms exposure: 50 ms
  options.head_state_wait_s = 5;
  vision::SimulatedCameras cameras(scene, geometry, camera, camera, vision::head_angles_from(head->head_track()),
                                   vision::fixed_flange(Pose<Lab, Flange>()), options,
                                   vision::HostClock::of(head->session()),
                                   vision::head_state_can_arrive(head->head_track()));
  vision::GazeControllerOptions control;
  control.lead_s = 0.03;
  vision::GazeController controller(geometry, camera, camera, control);
  const auto commander = vision::commander_for(*head, vision::fixed_flange(Pose<Lab, Flange>()));
  vision::GazeLoopOptions loop;
  loop.duration_s = duration_s;
  const BoardClockReading clock_before = read_board_clock(*head);
  const vision::GazeLoopRun run = vision::run_gaze_loop(cameras, *commander, controller, loop);
  const double skipped = skipped_ms(*head, clock_before);
  const vision::GazeLoopFigures& f = run.figures;
  std::printf(
      "on the firmware, 20 deg/s, 50 ms: retinal RMS %.2f px, worst %.2f px, lost %d/%d, saccades %d, "
      "depth %.0f mm, %llu frames dropped\n",
      f.rms_px, f.worst_px, f.lost_frames, f.frames, f.saccades, f.median_depth_mm,
      static_cast<unsigned long long>(cameras.dropped()));
  if (std::getenv("HEADKIT_TRACE_LOOP")) {
    for (const auto& smp : run.samples) {
      std::printf("t %7.1f ms  L %s  R %s  %s\n", smp.exposure_host_us / 1e3,
                  smp.left_px ? std::to_string((*smp.left_px - Pixel(127.5, 127.5)).norm()).c_str() : "lost",
                  smp.right_px ? std::to_string((*smp.right_px - Pixel(127.5, 127.5)).norm()).c_str() : "lost",
                  !smp.commanded                                   ? "-"
                  : smp.kind == vision::GazeCommand::Kind::saccade ? "SACCADE"
                                                                   : "pursuit");
    }
  }
  EXPECT_GT(f.frames, 10);  // of 72: a busy host may drop many
  EXPECT_NEAR(f.median_depth_mm, 1500, 150);
  // A QEMU head starved of CPU skips control time with its plants paused: the eyes then
  // stand still while the ball moves on, which says nothing of the loop.
  if (skipped > kSkippedTolerance_ms) {
    std::printf("the board skipped %.1f ms of control time: the retinal bounds are not checked\n", skipped);
    return;
  }
  EXPECT_EQ(f.lost_frames, 0);
  EXPECT_LT(f.rms_px, 5.0);
  EXPECT_LT(f.worst_px, 20.0);
}

INSTANTIATE_TEST_SUITE_P(SimAndQemu, CamerasOnTheHead,
                         testing::Values(DeviceProcess::Kind::sim, DeviceProcess::Kind::qemu), device_name);

}  // namespace
}  // namespace headkit::device
