// SPDX-License-Identifier: MIT
// The simulated cameras on a manual clock: each frame shows the head where it was at the
// frame's exposure (not when it was delivered), stamped and delivered on the camera's
// timing, dropping frames a slow program did not take, and refusing to guess a head
// state it does not have.
#include <gtest/gtest.h>

#include "headkit/device/errors.hpp"
#include "headkit/vision/blob_detector.hpp"
#include "headkit/vision/simulated_cameras.hpp"
#include "vision_test_support.hpp"

namespace headkit::vision {
namespace {

using test_support::ManualClock;

// The head turning its eyes at 0.25 rad/s and tilting at 0.1 rad/s: in 34 ms of visual
// delay, 8 mrad, some 8 px.
HeadAngles moving_head(double host_us) {
  const double t = host_us / 1e6;
  return {0.1 * t - 0.05, 0.25 * t - 0.1, -0.25 * t + 0.1};
}

TEST(SimulatedCameras, EachFrameShowsTheHeadAtItsExposureAndIsDeliveredAfterTheDelay) {
  ManualClock manual;
  manual.now = 1e6;
  const HeadGeometry geometry;
  const Intrinsics left = test_support::camera_models()[1], right = test_support::camera_models()[2];
  const auto flange = Pose<Lab, Flange>(RigidTransform::rot_z(0.3) * RigidTransform::translate(100, -50, 900));
  SimulatedCameraOptions options;
  options.frame_hz = 60;
  options.exposure_s = 0.008;
  options.transport_delay_s = 0.030;
  // A ball 1.5 m ahead of where the left eye looks at t = 1.1 s.
  const auto left_eye = flange * cam_pos<Eye::left>(geometry, moving_head(1.1e6));
  const Point<Lab> ball = left_eye * Point<frame::CamPos<Eye::left>>(0, 0, 1500);
  Scene scene;
  scene.balls.push_back({"ball", fixed_at(ball), 20, 240});
  SimulatedCameras cameras(scene, geometry, left, right, moving_head, fixed_flange(flange), options, manual.clock());
  double worst_px = 0, smallest_delay_shift_px = 1e9;
  for (uint64_t k = 0; k < 20; ++k) {
    const auto pair = cameras.next();
    ASSERT_TRUE(pair);
    for (Eye eye : {Eye::left, Eye::right}) {
      const CameraFrame& f = pair->of(eye);
      ASSERT_EQ(f.sequence, k);
      EXPECT_NEAR(f.exposure_host_us, 1e6 + 1e6 * (static_cast<double>(k) / 60.0 + 0.004), 1e-6);
      EXPECT_NEAR(f.delivered_host_us - f.exposure_host_us, 1e6 * options.visual_delay_s(), 1e-6);
      ASSERT_TRUE(f.head);
      const auto camera_at = [&](double us) {
        const HeadAngles h = moving_head(us);
        return eye == Eye::left ? (flange * cam_pos<Eye::left>(geometry, h)).transform()
                                : (flange * cam_pos<Eye::right>(geometry, h)).transform();
      };
      const Intrinsics& model = cameras.intrinsics(eye);
      const Pixel at_exposure = model.project(camera_at(f.exposure_host_us).inverse().apply(ball.vector()));
      const Pixel at_delivery = model.project(camera_at(f.delivered_host_us).inverse().apply(ball.vector()));
      const auto found = detect_bright_blob(f.image);
      ASSERT_TRUE(found) << "frame " << k;
      worst_px = std::max(worst_px, (found->centre_px - at_exposure).norm());
      smallest_delay_shift_px = std::min(smallest_delay_shift_px, (at_delivery - at_exposure).norm());
    }
  }
  EXPECT_LT(worst_px, 0.3);
  EXPECT_GT(smallest_delay_shift_px, 3.0) << "the head must move enough in the delay for this to test it";
  EXPECT_EQ(cameras.dropped(), 0U);
}

TEST(SimulatedCameras, AProgramTooSlowForTheFrameRateGetsTheNewestTwoAndTheRestAreCounted) {
  ManualClock manual;
  SimulatedCameraOptions options;  // 30 Hz, 4 ms exposure, 30 ms transport: frame k delivered at k/30 s + 34 ms
  SimulatedCameras cameras(Scene{}, HeadGeometry{}, Intrinsics{}, Intrinsics{}, moving_head,
                           fixed_flange(Pose<Lab, Flange>()), options, manual.clock());
  ASSERT_EQ(cameras.next()->left.sequence, 0U);
  EXPECT_NEAR(manual.now, 34000, 1e-6);
  manual.now += 1e6 * 10 / 30.0 + 5000;  // ten frame times and 5 ms spent on frame 0: frame 10 delivered 5 ms ago
  const auto late = cameras.next();
  EXPECT_EQ(late->left.sequence, 9U) << "the older of the two frames the grabber kept";
  EXPECT_EQ(cameras.dropped(), 8U) << "frames 1 to 8";
  EXPECT_EQ(cameras.next()->left.sequence, 10U);
  EXPECT_EQ(cameras.next()->left.sequence, 11U);
  EXPECT_EQ(cameras.dropped(), 8U);
}

TEST(SimulatedCameras, AHeadStateThatCanNeverArriveFailsAtOnceNotAfterTheWait) {
  ManualClock manual;
  SimulatedCameraOptions options;
  options.head_state_wait_s = 5;
  SimulatedCameras cameras(
      Scene{}, HeadGeometry{}, Intrinsics{}, Intrinsics{}, [](double) { return std::optional<HeadAngles>(); },
      fixed_flange(Pose<Lab, Flange>()), options, manual.clock(), [](double) { return false; });
  try {
    cameras.next();
    FAIL();
  } catch (const device::DeviceTimeout& e) {
    EXPECT_NE(std::string(e.what()).find("none can come"), std::string::npos) << e.what();
  }
  EXPECT_LT(manual.now, 1e5) << "it did not wait the 5 s";
}

TEST(SimulatedCameras, NoHeadStateAtTheExposureIsATimeoutThatSaysSoNotAGuess) {
  ManualClock manual;
  SimulatedCameras cameras(
      Scene{}, HeadGeometry{}, Intrinsics{}, Intrinsics{}, [](double) { return std::optional<HeadAngles>(); },
      fixed_flange(Pose<Lab, Flange>()), SimulatedCameraOptions{}, manual.clock());
  try {
    cameras.next();
    FAIL();
  } catch (const device::DeviceTimeout& e) {
    EXPECT_NE(std::string(e.what()).find("telemetry"), std::string::npos) << e.what();
  }
}

TEST(SimulatedCameras, BadOptionsAreRefusedNamingTheValue) {
  ManualClock manual;
  const auto make = [&](const SimulatedCameraOptions& o) {
    SimulatedCameras cameras(Scene{}, HeadGeometry{}, Intrinsics{}, Intrinsics{}, moving_head,
                             fixed_flange(Pose<Lab, Flange>()), o, manual.clock());
  };
  SimulatedCameraOptions o;
  o.frame_hz = 0;
  EXPECT_THROW(make(o), InvalidArgument);
  o = {};
  o.exposure_s = 0.1;  // longer than a 30 Hz frame
  try {
    make(o);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("exposure_s"), std::string::npos) << e.what();
  }
  o = {};
  o.noise_sigma = NAN;
  EXPECT_THROW(make(o), InvalidArgument);
}

}  // namespace
}  // namespace headkit::vision
