// SPDX-License-Identifier: MIT
#include "headkit/vision/view_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "headkit/angles.hpp"
#include "headkit/error.hpp"

namespace headkit::vision {
namespace {

struct Vec3f {
  float x, y, z;
  float dot(float rx, float ry, float rz) const { return x * rx + y * ry + z * rz; }
};
Vec3f to_float(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

}  // namespace

ViewRenderer::ViewRenderer(const Intrinsics& camera, int width_px, int height_px)
    : camera_(camera), width_(width_px), height_(height_px) {
  camera_.validate();
  if (width_px < 1 || height_px < 1 || width_px > 4096 || height_px > 4096) {
    std::ostringstream why;
    why << "view renderer: a " << width_px << " x " << height_px << " image (1..4096 px a side)";
    throw InvalidArgument(why.str());
  }
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  ray_x_.assign(n, 0);
  ray_y_.assign(n, 0);
  ray_z_.assign(n, 1);
  has_ray_.assign(n, 0);
  depth_mm_.assign(n, 0);
  for (int row = 0; row < height_; ++row) {
    for (int col = 0; col < width_; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * width_ + col;
      Pixel ideal;
      if (!camera_.try_undistort(Pixel(col, row), ideal)) continue;
      const Eigen::Vector3d ray = Eigen::Vector3d((ideal.x() - camera_.centre_x_px) / camera_.fx_px(),
                                                  (ideal.y() - camera_.centre_y_px) / camera_.fy_px(), 1)
                                      .normalized();
      ray_x_[i] = static_cast<float>(ray.x());
      ray_y_[i] = static_cast<float>(ray.y());
      ray_z_[i] = static_cast<float>(ray.z());
      has_ray_[i] = 1;
    }
  }
}

void ViewRenderer::render(const Scene& scene, const RigidTransform& camera_in_lab, double t_s, double noise_sigma,
                          cv::RNG& rng, cv::Mat& image) {
  const std::size_t n = ray_x_.size();
  grey_.create(height_, width_, CV_32FC1);
  float* const out = grey_.ptr<float>();
  const float empty = static_cast<float>(scene.empty_brightness);
  constexpr float kFar = std::numeric_limits<float>::max();
  constexpr float kHorizon_mm = 1e7F;  // 10 km: a plane seen further off is left out
  std::fill(out, out + n, empty);
  std::fill(depth_mm_.begin(), depth_mm_.end(), kFar);
  const Eigen::Matrix3d lab_to_camera = camera_in_lab.rotation().transpose();
  const Eigen::Vector3d eye = camera_in_lab.translation();

  // Planes: a ray r (camera frame, unit) meets the plane at distance t = h / (n_c . r),
  // h = n . (P0 - eye); there its texture coordinates are linear in t.
  for (const TexturedPlane& plane : scene.planes) {
    const Eigen::Vector3d normal = plane.normal();
    const double h = normal.dot(plane.origin() - Point<Lab>(eye));
    const Vec3f n_c = to_float(lab_to_camera * normal);
    const double per_mm = 1.0 / plane.texel_mm();
    const Vec3f u_c = to_float(lab_to_camera * plane.u_axis() * per_mm);
    const Vec3f v_c = to_float(lab_to_camera * plane.v_axis() * per_mm);
    const auto u0 = static_cast<float>(plane.u_axis().dot(eye - plane.origin().vector()) * per_mm);
    const auto v0 = static_cast<float>(plane.v_axis().dot(eye - plane.origin().vector()) * per_mm);
    const auto hf = static_cast<float>(h);
    for (std::size_t i = 0; i < n; ++i) {
      const float along = n_c.dot(ray_x_[i], ray_y_[i], ray_z_[i]);
      const float t = hf / along;
      // Behind, farther, beyond the horizon (a grazing ray: its texture coordinates would
      // overflow), or no ray.
      if (!(t > 0) || t >= depth_mm_[i] || t > kHorizon_mm || !has_ray_[i]) continue;
      depth_mm_[i] = t;
      out[i] = plane.texture_at(u0 + t * u_c.dot(ray_x_[i], ray_y_[i], ray_z_[i]),
                                v0 + t * v_c.dot(ray_x_[i], ray_y_[i], ray_z_[i]));
    }
  }

  // Balls, each over the pixels within its angular radius (+ three pixels of edge).
  const float pixel_rad = static_cast<float>(1.0 / std::max(camera_.fx_px(), camera_.fy_px()));
  for (const Ball& ball : scene.balls) {
    const Eigen::Vector3d centre = lab_to_camera * (ball.centre_at(t_s).vector() - eye);
    const double distance = centre.norm();
    if (!(distance > ball.radius_mm) || !std::isfinite(distance)) continue;  // the lens inside it, or lost
    const double half_angle = std::asin(ball.radius_mm / distance) + 3.0 * pixel_rad;
    if (half_angle >= kPi / 2) continue;
    const Vec3f c = to_float(centre);
    const Vec3f c_unit = to_float(centre / distance);
    const auto cos_limit = static_cast<float>(std::cos(half_angle));
    const auto radius = static_cast<float>(ball.radius_mm);
    const auto distance2 = static_cast<float>(distance * distance);
    const auto brightness = static_cast<float>(ball.brightness);
    for (std::size_t i = 0; i < n; ++i) {
      if (c_unit.dot(ray_x_[i], ray_y_[i], ray_z_[i]) < cos_limit || !has_ray_[i]) continue;
      const float along = c.dot(ray_x_[i], ray_y_[i], ray_z_[i]);  // the centre's foot on the ray
      const float off_axis = std::sqrt(std::max(distance2 - along * along, 0.0F));
      const float footprint_mm = along * pixel_rad;  // one pixel, at the ball
      const float coverage = std::clamp((radius - off_axis) / footprint_mm + 0.5F, 0.0F, 1.0F);
      if (coverage <= 0) continue;
      const float surface = along - std::sqrt(std::max(radius * radius - off_axis * off_axis, 0.0F));
      if (surface >= depth_mm_[i]) continue;  // behind what is already there
      depth_mm_[i] = surface;
      out[i] += coverage * (brightness - out[i]);
    }
  }

  if (noise_sigma > 0) {
    noise_.create(height_, width_, CV_32FC1);
    rng.fill(noise_, cv::RNG::NORMAL, 0.0, noise_sigma);
    grey_ += noise_;
  }
  grey_.convertTo(image, CV_8UC1);  // rounds and saturates to 0..255
}

}  // namespace headkit::vision
