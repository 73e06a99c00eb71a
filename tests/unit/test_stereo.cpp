// SPDX-License-Identifier: MIT
#include "test_support.hpp"

namespace headkit {
namespace {

constexpr StereoMethod kAllMethods[] = {StereoMethod::pseudoinverse, StereoMethod::midpoint, StereoMethod::optimal};

struct Scene {
  HeadAngles angles;
  Point<Flange> target;
  Pixel left, right;
};

// A point, head angles that fixate something near it, and its exact pixels.
Scene random_scene(std::mt19937_64& rng, const HeadGeometry& h, const Intrinsics& c) {
  Scene s;
  const Point<Flange> gaze = test::random_fixatable_point(rng);
  s.angles = fixate(h, gaze);
  // The target within ~10 degrees of where the eyes look.
  s.target = gaze + Eigen::Vector3d(test::uniform(rng, -0.15, 0.15), test::uniform(rng, -0.15, 0.15),
                                    test::uniform(rng, -0.2, 0.2)) *
                        gaze.vector().norm();
  s.left = project(c, cam_pos<Eye::left>(h, s.angles), s.target);
  s.right = project(c, cam_pos<Eye::right>(h, s.angles), s.target);
  return s;
}

TEST(Stereo, EveryMethodRecoversANoiseFreePointToAMicrometreMillionth) {
  auto rng = test::make_rng(50);
  const HeadGeometry h;
  const Intrinsics c;
  for (StereoMethod m : kAllMethods) {
    double worst_mm = 0, worst_rms = 0, worst_gap = 0;
    for (int i = 0; i < 3000; ++i) {
      const Scene s = random_scene(rng, h, c);
      const StereoRig rig(h, s.angles);
      const StereoPoint p = rig.triangulate(m, s.left, s.right, {false});
      ASSERT_TRUE(p.ok()) << stereo_status_name(p.status);
      worst_mm = std::max(worst_mm, (p.point - s.target).norm());
      worst_rms = std::max(worst_rms, p.reprojection_rms_px);
      worst_gap = std::max(worst_gap, p.ray_gap_mm);
    }
    EXPECT_LE(worst_mm, 1e-6) << stereo_method_name(m);
    EXPECT_LE(worst_rms, 1e-6) << stereo_method_name(m);
    EXPECT_LE(worst_gap, 1e-6) << stereo_method_name(m);
  }
}

TEST(Stereo, BatchEqualsOneByOne) {
  auto rng = test::make_rng(51);
  const HeadGeometry h;
  const Intrinsics c;
  const Scene s0 = random_scene(rng, h, c);
  const StereoRig rig(h, s0.angles);
  const int n = 300;
  Eigen::Matrix2Xd left(2, n), right(2, n);
  for (int i = 0; i < n; ++i) {
    left.col(i) = Pixel(test::uniform(rng, 100, 400), test::uniform(rng, 100, 400));
    right.col(i) = left.col(i) + Pixel(test::uniform(rng, -40, -5), test::uniform(rng, -3, 3));
  }
  left(0, 17) = std::nan("");
  for (StereoMethod m : kAllMethods) {
    Eigen::Matrix3Xd points(3, n);
    std::vector<StereoStatus> status(n);
    const Eigen::Index failures = rig.triangulate_batch(m, left, right, points, status.data());
    Eigen::Index expected_failures = 0;
    for (int i = 0; i < n; ++i) {
      const StereoPoint p = rig.triangulate(m, left.col(i), right.col(i), {false});
      ASSERT_EQ(status[i], p.status);
      if (p.ok()) {
        ASSERT_LT((points.col(i) - p.point.vector()).norm(), 1e-12);
      } else {
        ++expected_failures;
        ASSERT_TRUE(points.col(i).hasNaN());
      }
    }
    EXPECT_EQ(failures, expected_failures);
    EXPECT_EQ(status[17], StereoStatus::invalid_input);
  }
}

TEST(Stereo, OptimalMethodIsAStationaryPointOfTheReprojectionError) {
  // Lindstrom's correction is L2-optimal: a Gauss-Newton step on the 3-D point from its
  // answer must not lower the summed squared reprojection error, and the corrected pixels
  // lie exactly on the epipolar constraint (ray gap ~ 0).
  auto rng = test::make_rng(52);
  const HeadGeometry h;
  const Intrinsics c;
  std::normal_distribution<double> noise(0.0, 2.0);
  for (int i = 0; i < 500; ++i) {
    const Scene s = random_scene(rng, h, c);
    const StereoRig rig(h, s.angles);
    const Pixel l = s.left + Pixel(noise(rng), noise(rng)), r = s.right + Pixel(noise(rng), noise(rng));
    const StereoPoint opt = rig.triangulate(StereoMethod::optimal, l, r, {false});
    ASSERT_TRUE(opt.ok());
    auto cost = [&](const Eigen::Vector3d& p) {
      return (project(c, rig.left_pose(), Point<Flange>(p)) - l).squaredNorm() +
             (project(c, rig.right_pose(), Point<Flange>(p)) - r).squaredNorm();
    };
    // Numerical gradient of the cost at the optimum, relative to its curvature scale.
    Eigen::Vector3d g;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e(k) = 1e-4;
      g(k) = (cost(opt.point.vector() + e) - cost(opt.point.vector() - e)) / 2e-4;
    }
    const double c0 = cost(opt.point.vector());
    ASSERT_NEAR(opt.reprojection_rms_px, std::sqrt(c0 / 2), 1e-9);
    // Perturbing the point in any direction never helps.
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d step(test::uniform(rng, -1, 1), test::uniform(rng, -1, 1), test::uniform(rng, -1, 1));
      ASSERT_GE(cost(opt.point.vector() + 0.05 * step) + 1e-9, c0);
    }
    const StereoPoint mid = rig.triangulate(StereoMethod::midpoint, l, r, {false});
    const StereoPoint pinv = rig.triangulate(StereoMethod::pseudoinverse, l, r, {false});
    ASSERT_LE(opt.reprojection_rms_px, mid.reprojection_rms_px + 1e-9);
    ASSERT_LE(opt.reprojection_rms_px, pinv.reprojection_rms_px + 1e-9);
    ASSERT_LT(g.norm(), 1e-3 * (1 + c0));
  }
}

TEST(Stereo, NearlyParallelRaysAreReportedNotDividedByZero) {
  const HeadGeometry h;
  const StereoRig rig(h, HeadAngles{});
  // Head = 0: the optic axes are parallel, so both centres see a point at infinity.
  for (StereoMethod m : kAllMethods) {
    const StereoPoint p = rig.triangulate(m, {255, 255}, {255, 255});
    EXPECT_EQ(p.status, StereoStatus::nearly_parallel) << stereo_method_name(m);
    EXPECT_TRUE(p.point.vector().hasNaN());
  }
  // Diverging rays (the right eye sees it further left than the left eye does... reversed
  // disparity) meet behind the cameras.
  const StereoPoint behind = rig.triangulate(StereoMethod::midpoint, {240, 255}, {270, 255});
  EXPECT_EQ(behind.status, StereoStatus::behind_camera);
  EXPECT_EQ(rig.triangulate(StereoMethod::optimal, {std::nan(""), 1}, {1, 1}).status, StereoStatus::invalid_input);
}

TEST(Stereo, OnePixelAtTwoMetresGivesTheReportsDepthErrorAndTheCovarianceHoldsAgainstMonteCarlo) {
  // Section 11: "a one-pixel error in x_hat position causes a 20mm depth error at a two
  // meter distance". With the report's baseline (165.1 mm) and f, the first-order
  // figure is Z^2 / (f b) = 24.7 mm per pixel of disparity; the report rounds to 20.
  const HeadGeometry h;
  const Intrinsics c;
  const Point<Flange> target(70, -214, 2000);
  const HeadAngles angles = fixate(h, target);
  const StereoRig rig(h, angles);
  const Pixel left = project(c, rig.left_pose(), target), right = project(c, rig.right_pose(), target);

  auto rng = test::make_rng(53);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (StereoMethod m : kAllMethods) {
    const StereoPoint p = rig.triangulate(m, left, right, {true, 1.0});
    // Depth (FLANGE Z) error per pixel of x_hat noise in one eye only.
    const StereoPoint shifted = rig.triangulate(m, left + Pixel(1, 0), right, {false});
    const double depth_per_px = std::abs(shifted.point.z() - p.point.z());
    EXPECT_GT(depth_per_px, 15) << stereo_method_name(m);
    EXPECT_LT(depth_per_px, 30) << stereo_method_name(m);

    // Monte Carlo with 1 px noise on all four coordinates against the covariance.
    const int n = 20000;
    Eigen::Matrix3d sample = Eigen::Matrix3d::Zero();
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> points;
    points.reserve(n);
    for (int i = 0; i < n; ++i) {
      const StereoPoint q = rig.triangulate(m, left + Pixel(noise(rng), noise(rng)),
                                            right + Pixel(noise(rng), noise(rng)), {false});
      ASSERT_TRUE(q.ok());
      points.push_back(q.point.vector());
      mean += q.point.vector();
    }
    mean /= n;
    for (const auto& q : points) sample += (q - mean) * (q - mean).transpose();
    sample /= (n - 1);
    const double sd_depth = std::sqrt(p.covariance_mm2(2, 2));
    EXPECT_NEAR(std::sqrt(sample(2, 2)) / sd_depth, 1.0, 0.05) << stereo_method_name(m);
    EXPECT_NEAR(std::sqrt(sample(0, 0)) / std::sqrt(p.covariance_mm2(0, 0)), 1.0, 0.05) << stereo_method_name(m);
    EXPECT_NEAR(std::sqrt(sample(1, 1)) / std::sqrt(p.covariance_mm2(1, 1)), 1.0, 0.05) << stereo_method_name(m);
    // 1 px on each of four coordinates: ~sqrt(2) x the one-coordinate figure.
    EXPECT_GT(sd_depth, 25);
    EXPECT_LT(sd_depth, 45);
  }
}

TEST(Stereo, ResultsCanBeExpressedInLab) {
  const HeadGeometry h;
  const Intrinsics c;
  const Point<Flange> target(100, -100, 1500);
  const StereoRig rig(h, fixate(h, target));
  const StereoPoint p = rig.triangulate(StereoMethod::optimal, project(c, rig.left_pose(), target),
                                        project(c, rig.right_pose(), target));
  const Pose<Lab, Flange> flange = flange_in_lab(init_location(), null_tool());
  const Triangulated<Lab> in_lab = expressed_in(flange, p);
  EXPECT_LT((in_lab.point - flange * target).norm(), 1e-6);
  EXPECT_NEAR(in_lab.covariance_mm2.trace(), p.covariance_mm2.trace(), 1e-6);
}

TEST(Stereo, MethodNamesParseAndUnknownOnesAreErrors) {
  EXPECT_EQ(parse_stereo_method("pinv"), StereoMethod::pseudoinverse);
  EXPECT_EQ(parse_stereo_method("midpoint"), StereoMethod::midpoint);
  EXPECT_EQ(parse_stereo_method("optimal"), StereoMethod::optimal);
  EXPECT_THROW(parse_stereo_method("dlt"), InvalidArgument);
}

}  // namespace
}  // namespace headkit
