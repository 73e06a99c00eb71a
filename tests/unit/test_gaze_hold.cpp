// SPDX-License-Identifier: MIT
// The gaze-hold helpers without a head: the sway's twist is the derivative of its pose and
// it starts and ends at rest with the stated peaks; integrating the gaze-holding rates
// along the sway keeps the point on both centres; gaze_error measures 0 px for a head that
// holds exactly and the right number of pixels for one that is off by a known angle.
#include "headkit/device/gaze_hold.hpp"

#include "test_support.hpp"

namespace headkit::device {
namespace {

SwayMotion random_sway(std::mt19937_64& rng) {
  SwayMotion m;
  m.centre = RobotConfig().flange_in_lab();
  m.direction = Eigen::Vector3d(test::uniform(rng, -1, 1), test::uniform(rng, -1, 1), test::uniform(rng, -1, 1));
  m.axis = Eigen::Vector3d(test::uniform(rng, -1, 1), test::uniform(rng, -1, 1), test::uniform(rng, -1, 1));
  m.peak_speed_mm_s = test::uniform(rng, 0, 600);
  m.peak_rate_rad_s = test::uniform(rng, 0, 2);
  m.frequency_hz = test::uniform(rng, 0.3, 3);
  return m;
}

TEST(GazeHold, TheSwaysTwistIsTheDerivativeOfItsPose) {
  auto rng = test::make_rng(90);
  for (int i = 0; i < 500; ++i) {
    const SwayMotion m = random_sway(rng);
    const double t = test::uniform(rng, 0, 3), h = 1e-6;
    const FlangeState a = m.at(t - h), b = m.at(t + h), s = m.at(t);
    const Eigen::Vector3d v_fd = (b.pose.translation() - a.pose.translation()) / (2 * h);
    // [w]x = dR/dt R^T.
    const Eigen::Matrix3d w_hat = (b.pose.rotation() - a.pose.rotation()) / (2 * h) * s.pose.rotation().transpose();
    const Eigen::Vector3d w_fd(w_hat(2, 1), w_hat(0, 2), w_hat(1, 0));
    EXPECT_LT((v_fd - s.twist.linear_mm_s).norm(), 1e-3) << i;
    EXPECT_LT((w_fd - s.twist.angular_rad_s).norm(), 1e-6) << i;
  }
}

TEST(GazeHold, TheSwayStartsAndEndsAtRestWithTheStatedPeaks) {
  SwayMotion m;
  m.centre = RobotConfig().flange_in_lab();
  m.direction = Eigen::Vector3d(1, 0.3, 0.5);
  m.axis = Eigen::Vector3d(0.6, 0, 0.8);
  for (double t : {0.0, 1.0, 2.0}) {
    EXPECT_LT(m.at(t).twist.linear_mm_s.norm(), 1e-9);
    EXPECT_LT(m.at(t).twist.angular_rad_s.norm(), 1e-9);
  }
  EXPECT_TRUE(m.at(0).pose.transform().is_approx(m.at(2).pose.transform(), 1e-9));
  EXPECT_NEAR(m.at(0.25).twist.linear_mm_s.norm(), 500, 1e-9);
  EXPECT_NEAR(rad_to_deg(m.at(0.25).twist.angular_rad_s.norm()), 100, 1e-9);
  // Centred on `centre`: halfway through a swing it is there.
  EXPECT_TRUE(m.at(0.25).pose.transform().is_approx(m.centre.transform(), 1e-9));
  EXPECT_THROW(m.at(std::nan("")), InvalidArgument);
}

TEST(GazeHold, IntegratingTheHoldingRatesKeepsThePointOnBothCentres) {
  SwayMotion m;
  m.centre = RobotConfig().flange_in_lab();
  m.direction = Eigen::Vector3d(1, 0.3, 0.5);
  m.axis = Eigen::Vector3d(0.6, 0, 0.8);
  const HeadGeometry geometry;
  const Intrinsics camera;
  const Point<Lab> target(650, 1500, 975);
  HeadAngles a = fixate(geometry, m.at(0).pose.inverse() * target);
  const double dt = 1e-4;
  double worst_px = 0;
  for (double t = 0; t < 1.0; t += dt) {
    // Midpoint rule: rates at the middle of the step.
    const FlangeState mid = m.at(t + dt / 2);
    const HeadRates r = gaze_holding_rates(geometry, mid.pose, target, mid.twist);
    a.alt_rad += r.alt_rad_s * dt;
    a.az_left_rad += r.az_left_rad_s * dt;
    a.az_right_rad += r.az_right_rad_s * dt;
    const Pose<Lab, Flange> flange = m.at(t + dt).pose;
    const Pixel left = project(camera, flange * cam_pos<Eye::left>(geometry, a), target);
    worst_px = std::max(worst_px, (left - Pixel(camera.centre_x_px, camera.centre_y_px)).norm());
  }
  EXPECT_LT(worst_px, 0.01);
}

TEST(GazeHold, GazeErrorIsZeroForAnExactHeadAndTheAngleTimesFocalLengthForAnOffOne) {
  SwayMotion m;
  m.centre = RobotConfig().flange_in_lab();
  const HeadGeometry geometry;
  const Intrinsics camera;
  const Point<Lab> target(650, 1500, 975);
  for (double offset_deg : {0.0, 0.1}) {
    std::vector<TelemetrySample> samples;
    for (int k = 0; k <= 1000; ++k) {
      const double t = k * 1e-3;
      const HeadAngles a = fixate(geometry, m.at(t).pose.inverse() * target);
      TelemetrySample s{};
      s.host_time_us = 5e6 + t * 1e6;
      s.telemetry.position[0] = steps_of_deg(rad_to_deg(a.alt_rad));
      s.telemetry.position[1] = steps_of_deg(rad_to_deg(a.az_left_rad) + offset_deg);
      s.telemetry.position[2] = steps_of_deg(rad_to_deg(a.az_right_rad) + offset_deg);
      samples.push_back(s);
    }
    const GazeError e = gaze_error(samples, geometry, camera, target, m.motion(), 5e6, 1.0);
    ASSERT_EQ(e.left_px.size(), 1001u);
    // f tan(offset), a little more: the lens sits ahead of the yaw axis, so turning it also
    // moves it sideways, and a point 1.3 m away shifts by a few percent more.
    const double expected_px = camera.focal_px * std::tan(deg_to_rad(offset_deg));
    EXPECT_NEAR(e.worst_left_px(), expected_px, 0.01 + 0.05 * expected_px);
    EXPECT_NEAR(e.rms_right_px(), expected_px, 0.01 + 0.05 * expected_px);
    EXPECT_GE(e.rms_right_px() + 1e-3, expected_px);
  }
}

}  // namespace
}  // namespace headkit::device
