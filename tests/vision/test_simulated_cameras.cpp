// SPDX-License-Identifier: MIT
// The simulated cameras on a manual clock: each frame shows the head where it was at the
// frame's exposure (not when it was delivered), stamped and delivered on the camera's
// timing, dropping frames a slow program did not take, and refusing to guess a head
// state it does not have.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "headkit/device/errors.hpp"
#include "headkit/error.hpp"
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

// flange_twist_of against the closed-form twist SwayMotion gives (LAB: the origin's
// velocity, the angular velocity about it), on random sways about random FLANGE poses:
// within pi f span of the peak rates, the backward difference's own lag.
TEST(SimulatedCameras, FlangesTwistByDifferenceIsTheSwaysOwnInLab) {
  auto rng = test::make_rng(1806);
  for (int trial = 0; trial < 30; ++trial) {
    device::SwayMotion sway;
    sway.centre = Pose<Lab, Flange>(test_support::random_pose(rng));
    sway.direction = Eigen::Vector3d(test::uniform(rng, -1, 1), test::uniform(rng, -1, 1), test::uniform(rng, -1, 1));
    sway.axis = Eigen::Vector3d(test::uniform(rng, -1, 1), test::uniform(rng, -1, 1), test::uniform(rng, -1, 1));
    sway.peak_speed_mm_s = test::uniform(rng, 50, 600);
    sway.peak_rate_rad_s = test::uniform(rng, 0.2, 2.0);
    sway.frequency_hz = test::uniform(rng, 0.2, 2.0);
    const double start_us = test::uniform(rng, 0, 1e6);
    const FlangeAt flange = swaying_flange(sway, start_us);
    const double span_s = 0.002;
    const double lag = 3.141592653589793 * sway.frequency_hz * span_s;  // of the peak
    for (int k = 0; k < 20; ++k) {
      const double t_s = test::uniform(rng, 0.01, 3.0);
      const FlangeTwist got = flange_twist_of(flange, start_us + 1e6 * t_s, span_s);
      const FlangeTwist want = sway.at(t_s).twist;
      EXPECT_LT((got.linear_mm_s - want.linear_mm_s).norm(), 1.05 * lag * sway.peak_speed_mm_s + 1e-6) << t_s;
      EXPECT_LT((got.angular_rad_s - want.angular_rad_s).norm(), 1.05 * lag * sway.peak_rate_rad_s + 1e-9) << t_s;
    }
    // Before its start the sway stands at its starting pose, at rest.
    const FlangeTwist before = flange_twist_of(flange, start_us - 1e5, span_s);
    EXPECT_LT(before.linear_mm_s.norm() + before.angular_rad_s.norm(), 1e-9);
  }
  EXPECT_THROW(flange_twist_of(fixed_flange(Pose<Lab, Flange>()), 0, 0), InvalidArgument);
}

}  // namespace
}  // namespace headkit::vision
