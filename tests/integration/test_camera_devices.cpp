// SPDX-License-Identifier: MIT
// The simulated cameras on headkit-sim and the QEMU head: rendered from the head's own
// telemetry on the session's clock. With the head fixating a ball, the ball is imaged at
// both principal points; after a saccade of the left eye by 2 deg it has moved across the
// left image by what the camera model says, and not in the right; each frame is stamped
// on the telemetry's clock and delivered the visual delay after its exposure.
#include <gtest/gtest.h>

#include <cstdio>

#include "head_device_fixture.hpp"
#include "headkit/aiming.hpp"
#include "headkit/angles.hpp"
#include "headkit/vision/blob_detector.hpp"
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
  SimulatedCameras cameras(scene, geometry, camera, camera, vision::head_angles_from(head->track()),
                           vision::fixed_flange(flange), options, vision::HostClock::of(head->session()));
  // The ball's image in the next frame exposed after `after_us` (host clock).
  const auto centre = [&](Eye eye) {
    auto pair = cameras.next(2.0);
    while (pair->left.exposure_host_us < after_us) pair = cameras.next(2.0);
    const vision::CameraFrame& f = pair->of(eye);
    EXPECT_NEAR(f.delivered_host_us - f.exposure_host_us, 1e6 * options.visual_delay_s(), 5000)
        << "delivered late by more than 5 ms";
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

INSTANTIATE_TEST_SUITE_P(SimAndQemu, CamerasOnTheHead,
                         testing::Values(DeviceProcess::Kind::sim, DeviceProcess::Kind::qemu), device_name);

}  // namespace
}  // namespace headkit::device
