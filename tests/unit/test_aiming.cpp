// SPDX-License-Identifier: MIT
#include "test_support.hpp"

namespace headkit {
namespace {

TEST(Aiming, FixationReprojectsToTheImageCentreInBothEyes) {
  auto rng = test::make_rng(40);
  const HeadGeometry h;
  const Intrinsics c;
  double worst_px = 0;
  for (int i = 0; i < 20000; ++i) {
    const Point<Flange> target = test::random_fixatable_point(rng);
    const HeadAngles a = fixate(h, target);
    const Pixel left = project(c, cam_pos<Eye::left>(h, a), target);
    const Pixel right = project(c, cam_pos<Eye::right>(h, a), target);
    worst_px = std::max({worst_px, (left - Pixel(255, 255)).norm(), (right - Pixel(255, 255)).norm()});
  }
  EXPECT_LE(worst_px, 1e-9);
}

TEST(Aiming, BothEyesShareTheAltitude) {
  auto rng = test::make_rng(41);
  const HeadGeometry h;
  for (int i = 0; i < 1000; ++i) {
    const Point<Flange> target = test::random_fixatable_point(rng);
    EXPECT_NEAR(aim_eye(h, Eye::left, target).alt_rad, aim_eye(h, Eye::right, target).alt_rad, 1e-15);
  }
}

TEST(Aiming, PointStraightAheadOfAnEyeNeedsNoAzimuth) {
  const HeadGeometry h;
  // On the left eye's optic axis at Head = 0: x = LEFT, y = NECK + ALT_OFFSET.
  const HeadAngles a = fixate(h, Point<Flange>(-12.7, -149.2 - 65.1, 2000));
  EXPECT_NEAR(a.alt_rad, 0, 1e-12);
  EXPECT_NEAR(a.az_left_rad, 0, 1e-12);
  EXPECT_LT(a.az_right_rad, 0);
}

TEST(Aiming, TheReportsFormulaOnRawFlangeCoordinatesIsWrong) {
  // Section 10 applied to the point itself instead of relative to the tilt axis misses by
  // many pixels: the correction in docs/conventions.md matters.
  const HeadGeometry h;
  const Intrinsics c;
  const Point<Flange> target(300, 200, 1500);
  const double d = 65.1, y = target.y(), z = target.z();
  const double alt_raw = std::atan2(-y, z) - std::asin(d / std::hypot(y, z));
  const double az_raw = std::atan2(target.x() - h.left_offset_mm, z * std::cos(alt_raw) - y * std::sin(alt_raw));
  const Pixel px = project(c, cam_pos<Eye::left>(h, alt_raw, az_raw), target);
  EXPECT_GT((px - Pixel(255, 255)).norm(), 10);
}

TEST(Aiming, UnreachablePointsAreErrorsThatSayWhy) {
  const HeadGeometry h;
  auto message = [&](const Point<Flange>& p) {
    try {
      fixate(h, p);
    } catch (const Unreachable& e) {
      return std::string(e.what());
    }
    return std::string("fixated");
  };
  // On the tilt axis: inside the altitude-offset circle.
  EXPECT_NE(message(Point<Flange>(0, -149.2, 30)).find("altitude-offset circle"), std::string::npos);
  // Behind the head.
  EXPECT_NE(message(Point<Flange>(0, -149.2, -2000)).find("behind the head"), std::string::npos);
  // Far to the side of a head whose azimuth axes only reach +-30 degrees. (With the
  // default +-90 the closed form's azimuth always lies inside: the optic plane's forward
  // component h cos(b) is positive.)
  HeadGeometry narrow = h;
  narrow.az_range = {deg_to_rad(-30), deg_to_rad(30)};
  try {
    fixate(narrow, Point<Flange>(-3000, -200, 100));
    ADD_FAILURE() << "fixated a point 88 degrees to the side with +-30 degree azimuth axes";
  } catch (const Unreachable& e) {
    EXPECT_NE(std::string(e.what()).find("azimuth"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fixate(h, Point<Flange>(0, std::nan(""), 1000)), InvalidArgument);
}

TEST(Aiming, CentringAPixelIsExactForAPointAtThatDepth) {
  auto rng = test::make_rng(42);
  const HeadGeometry h;
  const Intrinsics c;
  for (int i = 0; i < 5000; ++i) {
    const EyeAngles now{test::uniform(rng, -0.4, 0.4), test::uniform(rng, -0.4, 0.4)};
    const Pixel px(test::uniform(rng, 0, 511), test::uniform(rng, 0, 511));
    const double depth = test::uniform(rng, 400, 5000);
    const Eye eye = i % 2 ? Eye::left : Eye::right;
    const RigidTransform cam = cam_pos_transform(h, eye, now.alt_rad, now.az_rad);
    const Eigen::Vector3d point = cam.apply(c.ray_through(px) * depth);
    const EyeAngles next = centre_pixel(h, c, eye, now, px, depth);
    const Pixel after = c.project(cam_pos_transform(h, eye, next.alt_rad, next.az_rad).inverse().apply(point));
    ASSERT_LT((after - Pixel(255, 255)).norm(), 1e-9);
  }
}

TEST(Aiming, CentringAtInfinityConvergesOnFarPoints) {
  const HeadGeometry h;
  const Intrinsics c;
  const EyeAngles now{0.1, -0.2};
  const Pixel px(400, 100);
  const RigidTransform cam = cam_pos_transform(h, Eye::left, now.alt_rad, now.az_rad);
  const Eigen::Vector3d far_point = cam.apply(c.ray_through(px) * 1e9);
  const EyeAngles next = centre_pixel(h, c, Eye::left, now, px);
  const Pixel after = c.project(cam_pos_transform(h, Eye::left, next.alt_rad, next.az_rad).inverse().apply(far_point));
  EXPECT_LT((after - Pixel(255, 255)).norm(), 1e-3);
}

TEST(Aiming, SmallAngleStepIsCloseNearTheCentreAndWorseAtTheEdge) {
  const HeadGeometry h;
  const Intrinsics c;
  const EyeAngles now{0, 0};
  auto error_px = [&](const Pixel& px) {
    const EyeAngles exact = centre_pixel(h, c, Eye::left, now, px);
    const EyeAngles step = centring_step_small_angle(c, px);
    return std::hypot(rad_to_deg(step.az_rad - exact.az_rad) * c.model_pixels_per_deg_x(),
                      rad_to_deg(step.alt_rad - exact.alt_rad) * c.model_pixels_per_deg_y());
  };
  // The measured constants are 3.5% off the model's slope: 10 px out, well under a pixel.
  EXPECT_LT(error_px({265, 255}), 1.0);
  EXPECT_GT(error_px({500, 30}), error_px({265, 255}));
  // Direction: a pixel up and to the right needs +az and +alt.
  const EyeAngles s = centring_step_small_angle(c, {300, 200});
  EXPECT_GT(s.az_rad, 0);
  EXPECT_GT(s.alt_rad, 0);
}

}  // namespace
}  // namespace headkit
