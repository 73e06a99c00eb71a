// SPDX-License-Identifier: MIT
#include "test_support.hpp"

namespace headkit {
namespace {

TEST(Camera, DefaultsAreTheReportsConstants) {
  const Intrinsics c;
  EXPECT_EQ(c.focal_px, 980.5);
  EXPECT_EQ(c.aspect, 1.289);
  EXPECT_EQ(c.centre_x_px, 255);
  EXPECT_EQ(c.centre_y_px, 255);
  EXPECT_EQ(c.measured_pixels_per_deg_x, 17.75);
  EXPECT_EQ(c.measured_pixels_per_deg_y, 22.79);
}

TEST(Camera, ModelSlopesDisagreeWithTheMeasuredOnesByAboutThreeAndAHalfPercent) {
  const Intrinsics c;
  EXPECT_NEAR(c.model_pixels_per_deg_x(), 17.11, 0.005);
  EXPECT_NEAR(c.model_pixels_per_deg_y(), 22.06, 0.005);
  EXPECT_NEAR(c.measured_pixels_per_deg_x / c.model_pixels_per_deg_x(), 1.037, 0.003);
  EXPECT_NEAR(c.measured_pixels_per_deg_y / c.model_pixels_per_deg_y(), 1.033, 0.003);
}

TEST(Camera, ProjectionMatchesTheCMatrixAndPhysPixel) {
  auto rng = test::make_rng(30);
  const Intrinsics c;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p(test::uniform(rng, -1000, 1000), test::uniform(rng, -1000, 1000),
                            test::uniform(rng, 1, 5000));
    const Eigen::Vector4d h = c.c_matrix() * p.homogeneous();
    const Eigen::Vector3d n = normalize_homogeneous(h);
    const Pixel px = c.project(p);
    ASSERT_NEAR(px.x(), n.x() + 255, 1e-9);
    ASSERT_NEAR(px.y(), n.y() + 255, 1e-9);
  }
  // The optic axis lands on the centre, and Y is down: a point below the axis has y_hat > 255.
  EXPECT_EQ(c.project({0, 0, 1000}), Pixel(255, 255));
  EXPECT_GT(c.project({0, 10, 1000}).y(), 255);
}

TEST(Camera, BackProjectionRoundTrips) {
  auto rng = test::make_rng(31);
  const Intrinsics c;
  const HeadGeometry h;
  for (int i = 0; i < 2000; ++i) {
    const Pose<Flange, CamL> cam = cam_pos<Eye::left>(h, test::uniform(rng, -0.5, 0.5), test::uniform(rng, -0.5, 0.5));
    const Pixel px(test::uniform(rng, 0, 511), test::uniform(rng, 0, 511));
    const Ray<Flange> ray = back_project(c, cam, px);
    const Point<Flange> p = ray.origin + test::uniform(rng, 100, 5000) * ray.direction.vector();
    ASSERT_LT((project(c, cam, p) - px).norm(), 1e-9);
  }
}

TEST(Camera, PointAtOrBehindTheLensPlaneIsAnError) {
  const Intrinsics c;
  EXPECT_THROW(c.project({1, 2, 0}), BehindCamera);
  EXPECT_THROW(c.project({1, 2, -5}), BehindCamera);
  EXPECT_THROW(c.project({std::nan(""), 2, 5}), InvalidArgument);
  Pixel px;
  EXPECT_FALSE(c.try_project({0, 0, -1}, px));
  try {
    c.project({1, 2, -5});
  } catch (const BehindCamera& e) {
    EXPECT_NE(std::string(e.what()).find("behind the lens plane"), std::string::npos);
  }
}

TEST(Camera, ExactAngleToPixelIsTheAtanModel) {
  auto rng = test::make_rng(32);
  const Intrinsics c;
  for (int i = 0; i < 2000; ++i) {
    const double a = test::uniform(rng, -0.4, 0.4);
    // A ray at angle a in the X-Z plane.
    const Pixel px = c.project({std::sin(a), 0, std::cos(a)});
    ASSERT_NEAR(px.x() - 255, c.x_offset_px_of_angle(a), 1e-9);
    ASSERT_NEAR(c.angle_of_x_offset(px.x() - 255), a, 1e-12);
    const Pixel py = c.project({0, std::sin(a), std::cos(a)});
    ASSERT_NEAR(py.y() - 255, c.y_offset_px_of_angle(a), 1e-9);
    ASSERT_NEAR(c.angle_of_y_offset(py.y() - 255), a, 1e-12);
  }
  // "Off by a few pixels in the periphery": at 14 deg (the image edge, 255 px) the
  // small-angle model slope and the exact model differ by several pixels.
  const double edge = deg_to_rad(14);
  const double diff = c.x_offset_px_of_angle(edge) - c.model_pixels_per_deg_x() * 14;
  EXPECT_GT(diff, 2);
  EXPECT_LT(diff, 20);
}

TEST(Camera, BatchProjectionEqualsOneByOneAndNamesTheBadPoint) {
  auto rng = test::make_rng(33);
  const Intrinsics c;
  const RigidTransform world_to_cam = test::random_transform(rng, 10);
  Eigen::Matrix3Xd points(3, 500);
  for (int i = 0; i < 500; ++i) {
    points.col(i) = world_to_cam.inverse().apply(
        Eigen::Vector3d(test::uniform(rng, -500, 500), test::uniform(rng, -500, 500), test::uniform(rng, 100, 5000)));
  }
  Eigen::Matrix2Xd pixels(2, 500);
  project_batch(c, world_to_cam, points, pixels);
  for (int i = 0; i < 500; ++i) ASSERT_LT((pixels.col(i) - c.project(world_to_cam.apply(points.col(i)))).norm(), 1e-9);

  points.col(7) = world_to_cam.inverse().apply(Eigen::Vector3d(0, 0, -10));
  try {
    project_batch(c, world_to_cam, points, pixels);
    ADD_FAILURE() << "a point behind the camera was projected";
  } catch (const BehindCamera& e) {
    EXPECT_NE(std::string(e.what()).find("point 7"), std::string::npos) << e.what();
  }
  Eigen::Matrix2Xd too_few(2, 3);
  EXPECT_THROW(project_batch(c, world_to_cam, points, too_few), InvalidArgument);
}

TEST(Camera, InvalidIntrinsicsAreRejected) {
  Intrinsics c;
  c.focal_px = 0;
  EXPECT_THROW(c.validate(), InvalidArgument);
  c = Intrinsics{};
  c.aspect = -1;
  EXPECT_THROW(c.validate(), InvalidArgument);
}

}  // namespace
}  // namespace headkit
