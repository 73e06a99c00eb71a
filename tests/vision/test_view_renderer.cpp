// SPDX-License-Identifier: MIT
// The rendered view against the camera model: a ball lands where Intrinsics::project puts
// its centre (lens distortion included), the wall's texture where its ray meets it, the
// noise as asked; what is behind the wall is hidden.
#include <gtest/gtest.h>

#include <cmath>

#include "headkit/vision/blob_detector.hpp"
#include "headkit/vision/view_renderer.hpp"
#include "vision_test_support.hpp"

namespace headkit::vision {
namespace {

using test_support::camera_models;
using test_support::random_pose;

// A wall facing the camera `depth_mm` along its axis, in LAB.
TexturedPlane wall_facing(const RigidTransform& camera_in_lab, double depth_mm) {
  const Eigen::Matrix3d& r = camera_in_lab.rotation();
  return TexturedPlane(Point<Lab>(camera_in_lab.apply(Eigen::Vector3d(0, 0, depth_mm))), r.col(0), r.col(1), 5.0, 7);
}

TEST(ViewRenderer, ABallLandsWhereTheCameraModelProjectsItsCentreWithinAThirdOfAPixel) {
  auto rng = test::make_rng(1802);
  double worst_px = 0;
  int trials = 0;
  for (const Intrinsics& camera : camera_models()) {
    ViewRenderer renderer(camera);
    cv::RNG noise(5);
    cv::Mat image;
    for (int trial = 0; trial < 30; ++trial) {
      const RigidTransform camera_in_lab = random_pose(rng);
      // A ball seen at a random pixel, small enough (<= 0.02 rad) that the perspective
      // offset of a sphere's outline from its centre's image stays under 0.05 px.
      const Pixel wanted(test::uniform(rng, 50, 460), test::uniform(rng, 50, 460));
      const double depth = test::uniform(rng, 800, 3000);
      const double radius = test::uniform(rng, 0.008, 0.02) * depth;
      const Eigen::Vector3d in_camera = camera.ray_through(wanted) * depth;
      Scene scene;
      scene.planes.push_back(wall_facing(camera_in_lab, depth + 400));
      scene.balls.push_back({"ball", fixed_at(Point<Lab>(camera_in_lab.apply(in_camera))), radius, 240});
      renderer.render(scene, camera_in_lab, 0, 2.0, noise, image);
      const auto found = detect_bright_blob(image);
      ASSERT_TRUE(found) << "trial " << trial;
      const Pixel expected = camera.project(in_camera);
      worst_px = std::max(worst_px, (found->centre_px - expected).norm());
      EXPECT_NEAR(found->radius_px, camera.fx_px() * radius / depth, 0.1 * camera.fx_px() * radius / depth + 0.5);
      ++trials;
    }
  }
  std::printf("ball centre from its projection over %d views: worst %.3f px\n", trials, worst_px);
  EXPECT_LT(worst_px, 0.3);  // 2 grey levels of noise on the edge, JPEG-free
}

TEST(ViewRenderer, LensDistortionIsInTheImageNotOnlyInTheModel) {
  const Intrinsics barrel = camera_models()[1];
  ViewRenderer renderer(barrel);
  cv::RNG noise(1);
  cv::Mat image;
  const RigidTransform camera_in_lab = RigidTransform::identity();
  // Near a corner the barrel lens moves the image several pixels toward the centre.
  const Eigen::Vector3d in_camera = barrel.ray_through(Pixel(70, 80)) * 1500;
  Pixel pinhole;
  Intrinsics no_lens = barrel;
  no_lens.distortion = Distortion();
  pinhole = no_lens.project(in_camera);
  ASSERT_GT((pinhole - Pixel(70, 80)).norm(), 3.0) << "the lens must matter here for the test to mean anything";
  Scene scene;
  scene.balls.push_back({"ball", fixed_at(Point<Lab>(in_camera)), 15, 240});
  renderer.render(scene, camera_in_lab, 0, 0, noise, image);
  const auto found = detect_bright_blob(image);
  ASSERT_TRUE(found);
  EXPECT_LT((found->centre_px - Pixel(70, 80)).norm(), 0.25);
}

TEST(ViewRenderer, TheWallShowsItsTextureWhereEachRayMeetsIt) {
  auto rng = test::make_rng(1803);
  for (const Intrinsics& camera : camera_models()) {
    ViewRenderer renderer(camera);
    cv::RNG noise(1);
    cv::Mat image;
    const RigidTransform camera_in_lab = random_pose(rng);
    // Tilted 30 degrees about the camera's X: depth varies across the image.
    const Eigen::Matrix3d tilt = camera_in_lab.rotation() *
                                 Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const TexturedPlane wall(Point<Lab>(camera_in_lab.apply(Eigen::Vector3d(0, 0, 2000))), tilt.col(0), tilt.col(1),
                             4.0, 3);
    Scene scene;
    scene.planes.push_back(wall);
    renderer.render(scene, camera_in_lab, 0, 0, noise, image);
    double worst = 0;
    for (int q = 0; q < 500; ++q) {
      const int col = static_cast<int>(rng() % 512), row = static_cast<int>(rng() % 512);
      const Eigen::Vector3d ray = camera_in_lab.rotation() * camera.unit_ray_through(Pixel(col, row));
      const Eigen::Vector3d eye = camera_in_lab.translation();
      const double t = wall.normal().dot(wall.origin().vector() - eye) / wall.normal().dot(ray);
      if (!(t > 0)) continue;
      const Eigen::Vector3d hit = eye + t * ray - wall.origin().vector();
      const double expected = wall.texture_at(static_cast<float>(hit.dot(wall.u_axis()) / 4.0),
                                              static_cast<float>(hit.dot(wall.v_axis()) / 4.0));
      worst = std::max(worst, std::abs(image.at<uint8_t>(row, col) - expected));
    }
    EXPECT_LE(worst, 1.0) << "grey levels";
  }
}

TEST(ViewRenderer, NoiseHasTheAskedSpreadAndTheSeedReplaysIt) {
  ViewRenderer renderer(Intrinsics{});
  Scene scene;
  scene.empty_brightness = 128;
  cv::RNG a(42), b(42);
  cv::Mat first, second;
  renderer.render(scene, RigidTransform::identity(), 0, 5.0, a, first);
  renderer.render(scene, RigidTransform::identity(), 0, 5.0, b, second);
  cv::Scalar mean, spread;
  cv::meanStdDev(first, mean, spread);
  EXPECT_NEAR(mean[0], 128, 0.1);
  EXPECT_NEAR(spread[0], 5.0, 0.15);  // rounding to whole levels adds 1/12 of variance
  EXPECT_EQ(cv::norm(first, second, cv::NORM_INF), 0);
}

TEST(ViewRenderer, ABallBehindTheWallIsHiddenAndOneInFrontIsSeen) {
  const Intrinsics camera;
  ViewRenderer renderer(camera);
  cv::RNG noise(1);
  cv::Mat image;
  Scene scene;
  scene.planes.push_back(wall_facing(RigidTransform::identity(), 2000));
  scene.balls.push_back({"behind", fixed_at(Point<Lab>(0, 0, 2500)), 30, 240});
  renderer.render(scene, RigidTransform::identity(), 0, 0, noise, image);
  EXPECT_FALSE(detect_bright_blob(image));
  scene.balls.push_back({"in front", fixed_at(Point<Lab>(100, 0, 1500)), 30, 240});
  renderer.render(scene, RigidTransform::identity(), 0, 0, noise, image);
  const auto found = detect_bright_blob(image);
  ASSERT_TRUE(found);
  EXPECT_LT((found->centre_px - camera.project(Eigen::Vector3d(100, 0, 1500))).norm(), 0.25);
}

TEST(ViewRenderer, BadSizesAndPlanesAreRefusedNamingWhatIsWrong) {
  EXPECT_THROW(ViewRenderer(Intrinsics{}, 0, 512), InvalidArgument);
  Intrinsics broken;
  broken.focal_px = -1;
  EXPECT_THROW(ViewRenderer{broken}, InvalidArgument);
  try {
    const TexturedPlane skewed(Point<Lab>(), Eigen::Vector3d::UnitX(), Eigen::Vector3d(1, 1, 0).normalized());
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("orthogonal"), std::string::npos) << e.what();
  }
  EXPECT_THROW(TexturedPlane(Point<Lab>(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 4, 1, 240, 40),
               InvalidArgument);
  EXPECT_THROW(detect_bright_blob(cv::Mat(4, 4, CV_32FC1)), InvalidArgument);
}

}  // namespace
}  // namespace headkit::vision
