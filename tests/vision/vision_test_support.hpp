// SPDX-License-Identifier: MIT
// Shared by the vision tests: camera models with and without lens distortion, random
// camera poses, and a manual clock.
#pragma once

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "headkit/camera.hpp"
#include "headkit/error.hpp"
#include "headkit/rigid.hpp"
#include "headkit/vision/host_clock.hpp"
#include "seeded_rng.hpp"

namespace headkit::vision::test_support {

// The report's pinhole; a barrel lens; a decentred, tangential, pincushion one.
inline std::vector<Intrinsics> camera_models() {
  Intrinsics pinhole;
  Intrinsics barrel;
  barrel.distortion.k1 = -0.28;
  barrel.distortion.k2 = 0.12;
  Intrinsics odd;
  odd.focal_px = 700;
  odd.aspect = 1.1;
  odd.centre_x_px = 262.5;
  odd.centre_y_px = 247.0;
  odd.distortion.k1 = 0.15;
  odd.distortion.p1 = 0.002;
  odd.distortion.p2 = -0.0015;
  return {pinhole, barrel, odd};
}

inline RigidTransform random_pose(std::mt19937_64& rng) {
  const Eigen::Quaterniond q(test::uniform(rng, -1, 1), test::uniform(rng, -1, 1), test::uniform(rng, -1, 1),
                             test::uniform(rng, -1, 1));
  return {
      q.normalized().toRotationMatrix(),
      Eigen::Vector3d(test::uniform(rng, -2000, 2000), test::uniform(rng, -2000, 2000), test::uniform(rng, 0, 2000))};
}

// A clock that moves only when slept on (or advanced): next() runs at once.
struct ManualClock {
  double now = 0;
  HostClock clock() {
    return {[this] { return now; }, [this](double until) { now = std::max(now, until); }};
  }
};

}  // namespace headkit::vision::test_support
