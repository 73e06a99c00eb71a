// SPDX-License-Identifier: MIT
// What the simulated cameras see (simulated_cameras.hpp): textured planes (a wall, a
// table top) and balls moving along paths, all in LAB, in millimetres, brightness on
// 0..255 grey. The scene is a pure description: it knows the time only as the argument
// of a ball's path (seconds from the scene's start).
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "headkit/pose.hpp"

namespace headkit::vision {

// A plane through `origin` spanned by the unit, orthogonal `u_axis` and `v_axis` (LAB),
// painted with a smooth random texture that repeats every 256 texels: a surface with
// enough detail to show image motion and none of the aliasing of hard edges.
class TexturedPlane {
 public:
  static constexpr int kTexels = 256;  // texture period, in texels, along u and v

  // InvalidArgument unless the axes are finite, unit and orthogonal (1e-9), texel_mm is
  // positive and finite, and mean +- contrast stays within 0..255.
  TexturedPlane(const Point<Lab>& origin, const Eigen::Vector3d& u_axis, const Eigen::Vector3d& v_axis,
                double texel_mm = 4.0, uint32_t seed = 1, double mean = 100, double contrast = 45);

  const Point<Lab>& origin() const { return origin_; }
  const Eigen::Vector3d& u_axis() const { return u_; }
  const Eigen::Vector3d& v_axis() const { return v_; }
  Eigen::Vector3d normal() const { return u_.cross(v_); }
  double texel_mm() const { return texel_mm_; }
  // The grey level at texel coordinates (u, v) (bilinear, wrapping). Inline: the
  // renderer calls it for every pixel.
  float texture_at(float u_texels, float v_texels) const {
    const float fu = std::floor(u_texels), fv = std::floor(v_texels);
    const float wu = u_texels - fu, wv = v_texels - fv;
    constexpr int mask = kTexels - 1;
    // Through int64: a far texel coordinate (a ray grazing the plane) must wrap, not overflow.
    const int u0 = static_cast<int>(static_cast<int64_t>(fu) & mask),
              v0 = static_cast<int>(static_cast<int64_t>(fv) & mask);
    const int u1 = (u0 + 1) & mask, v1 = (v0 + 1) & mask;
    const float* t = texture_->data();
    const float top = t[v0 * kTexels + u0] + wu * (t[v0 * kTexels + u1] - t[v0 * kTexels + u0]);
    const float bottom = t[v1 * kTexels + u0] + wu * (t[v1 * kTexels + u1] - t[v1 * kTexels + u0]);
    return top + wv * (bottom - top);
  }
  const float* texels() const { return texture_->data(); }  // kTexels x kTexels, row v

 private:
  Point<Lab> origin_;
  Eigen::Vector3d u_, v_;
  double texel_mm_;
  std::shared_ptr<const std::vector<float>> texture_;  // shared by copies of the scene
};

// Where a ball's centre is t_s seconds after the scene starts (LAB).
using BallPath = std::function<Point<Lab>(double t_s)>;

struct Ball {
  std::string name;
  BallPath centre_at;
  double radius_mm = 25;
  double brightness = 240;  // uniformly lit: its image is a disc (an ellipse off-axis)
};

// Paths for a ball.
// Standing still.
BallPath fixed_at(const Point<Lab>& point);
// Turning about `axis` (LAB, through `pivot`) at a constant rate from `start`: seen from
// the pivot, a target moving at rate_deg_s (the pursuit figures' 10, 20, 40 deg/s).
BallPath circling(const Point<Lab>& pivot, const Eigen::Vector3d& axis, const Point<Lab>& start, double rate_deg_s);
// Swinging about `axis` through `pivot`: the angle amplitude_deg sin(2 pi f t) from `start`.
BallPath swinging(const Point<Lab>& pivot, const Eigen::Vector3d& axis, const Point<Lab>& start, double amplitude_deg,
                  double frequency_hz);
// Appearing at t_jump_s: at `before` until then, at `after` from then on (a saccade's target).
BallPath jumping(const Point<Lab>& before, const Point<Lab>& after, double t_jump_s);

struct Scene {
  std::vector<TexturedPlane> planes;
  std::vector<Ball> balls;
  double empty_brightness = 30;  // where a ray meets nothing

  // The demo's scene for a head looking along LAB +X from `eyes` (the midpoint between
  // the cameras): a wall `wall_distance_mm` ahead (normal along -X) and a floor 600 mm
  // below the eyes. No balls: add them.
  static Scene room_ahead_of(const Point<Lab>& eyes, double wall_distance_mm = 3000);
};

}  // namespace headkit::vision
