// SPDX-License-Identifier: MIT
// One camera's view of a Scene, rendered by casting each pixel's ray: the ray comes from
// the camera model (camera.hpp), lens distortion included, so a point of the scene lands
// where Intrinsics::project puts it. Balls are drawn with one-pixel soft edges (their
// coverage of each pixel), so a blob's centroid is sub-pixel true. Gaussian pixel noise
// is added last, and the image is 8-bit grey (CV_8UC1), row 0 at the top.
//
// Not thread-safe per object (its scratch buffers); one renderer per camera thread.
// Cost: a 512 x 512 view in about 6 ms on one core (tests/bench/bench_vision.cpp).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "headkit/camera.hpp"
#include "headkit/rigid.hpp"
#include "headkit/vision/scene.hpp"

namespace headkit::vision {

class ViewRenderer {
 public:
  // InvalidArgument unless the camera validates and the size is 1..4096 px a side.
  // Pixels where the lens model cannot be inverted (far outside a strongly distorted
  // lens's one-to-one region) stay at the scene's empty brightness.
  ViewRenderer(const Intrinsics& camera, int width_px = 512, int height_px = 512);

  int width_px() const { return width_; }
  int height_px() const { return height_; }
  const Intrinsics& camera() const { return camera_; }

  // The scene at t_s (its balls' time) seen by a camera whose pose in LAB is
  // `camera_in_lab` (its frame as camera.hpp's: Z along the optic axis, X right, Y down),
  // into `image` (reallocated to CV_8UC1 of the renderer's size if it is not already).
  // noise_sigma: the standard deviation of the grey-level noise, from `rng`.
  void render(const Scene& scene, const RigidTransform& camera_in_lab, double t_s, double noise_sigma, cv::RNG& rng,
              cv::Mat& image);

 private:
  Intrinsics camera_;
  int width_, height_;
  // Each pixel's unit ray in the camera frame (SoA), and whether it has one.
  std::vector<float> ray_x_, ray_y_, ray_z_;
  std::vector<uint8_t> has_ray_;
  std::vector<float> depth_mm_;  // scratch: the nearest surface along each ray
  cv::Mat grey_, noise_;         // scratch: float image, noise
};

}  // namespace headkit::vision
