// SPDX-License-Identifier: MIT
#include "headkit/vision/scene.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <sstream>

#include "headkit/angles.hpp"
#include "headkit/error.hpp"

namespace headkit::vision {
namespace {

// A smooth, periodic random texture: a sum of cosines with whole numbers of periods
// across the tile, so it wraps without a seam; normalised to mean +- contrast.
std::shared_ptr<const std::vector<float>> make_texture(uint32_t seed, double mean, double contrast) {
  constexpr int n = TexturedPlane::kTexels;
  constexpr int kWaves = 14;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> cycles(1, 14);
  std::uniform_real_distribution<double> phase(0, 2 * kPi);
  struct Wave {
    double fu, fv, phase, amplitude;
  };
  std::vector<Wave> waves;
  for (int k = 0; k < kWaves; ++k) {
    const int fu = cycles(rng) * (rng() % 2 ? 1 : -1), fv = cycles(rng);
    waves.push_back({2 * kPi * fu / n, 2 * kPi * fv / n, phase(rng), 1.0 / std::hypot(fu, fv)});
  }
  std::vector<double> raw(static_cast<std::size_t>(n) * n);
  double lo = 1e300, hi = -1e300;
  for (int v = 0; v < n; ++v) {
    for (int u = 0; u < n; ++u) {
      double sum = 0;
      for (const Wave& w : waves) sum += w.amplitude * std::cos(w.fu * u + w.fv * v + w.phase);
      raw[static_cast<std::size_t>(v) * n + u] = sum;
      lo = std::min(lo, sum);
      hi = std::max(hi, sum);
    }
  }
  auto texture = std::make_shared<std::vector<float>>(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    (*texture)[i] = static_cast<float>(mean + contrast * (2 * (raw[i] - lo) / (hi - lo) - 1));
  }
  return texture;
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

TexturedPlane::TexturedPlane(const Point<Lab>& origin, const Eigen::Vector3d& u_axis, const Eigen::Vector3d& v_axis,
                             double texel_mm, uint32_t seed, double mean, double contrast)
    : origin_(origin), u_(u_axis), v_(v_axis), texel_mm_(texel_mm) {
  std::ostringstream why;
  if (!finite(origin.vector()) || !finite(u_axis) || !finite(v_axis)) why << "a coordinate is not finite";
  else if (std::abs(u_axis.norm() - 1) > 1e-9 || std::abs(v_axis.norm() - 1) > 1e-9) why << "an axis is not unit";
  else if (std::abs(u_axis.dot(v_axis)) > 1e-9) why << "the axes are not orthogonal";
  else if (!(texel_mm > 0) || !std::isfinite(texel_mm)) why << "texel_mm " << texel_mm << " is not positive";
  else if (!(contrast >= 0) || !(mean - contrast >= 0) || !(mean + contrast <= 255))
    why << "mean " << mean << " +- contrast " << contrast << " leaves 0..255";
  if (!why.str().empty()) throw InvalidArgument("textured plane: " + why.str());
  texture_ = make_texture(seed, mean, contrast);
}

BallPath fixed_at(const Point<Lab>& point) {
  return [point](double) { return point; };
}

BallPath circling(const Point<Lab>& pivot, const Eigen::Vector3d& axis, const Point<Lab>& start, double rate_deg_s) {
  const Eigen::Vector3d unit = axis.normalized();
  const Eigen::Vector3d arm = start - pivot;
  return [pivot, unit, arm, rate_deg_s](double t_s) {
    return pivot + Eigen::AngleAxisd(deg_to_rad(rate_deg_s * t_s), unit) * arm;
  };
}

BallPath swinging(const Point<Lab>& pivot, const Eigen::Vector3d& axis, const Point<Lab>& start, double amplitude_deg,
                  double frequency_hz) {
  const Eigen::Vector3d unit = axis.normalized();
  const Eigen::Vector3d arm = start - pivot;
  return [pivot, unit, arm, amplitude_deg, frequency_hz](double t_s) {
    const double angle_deg = amplitude_deg * std::sin(2 * kPi * frequency_hz * t_s);
    return pivot + Eigen::AngleAxisd(deg_to_rad(angle_deg), unit) * arm;
  };
}

BallPath jumping(const Point<Lab>& before, const Point<Lab>& after, double t_jump_s) {
  return [before, after, t_jump_s](double t_s) { return t_s < t_jump_s ? before : after; };
}

Scene Scene::room_ahead_of(const Point<Lab>& eyes, double wall_distance_mm) {
  Scene scene;
  // The wall: facing the head, its texture's u along LAB +Y, v along LAB -Z (image-like).
  scene.planes.emplace_back(eyes + Eigen::Vector3d(wall_distance_mm, 0, 0), Eigen::Vector3d::UnitY(),
                            -Eigen::Vector3d::UnitZ(), 6.0, 11, 105, 50);
  // The floor: 600 mm below the eyes, darker and finer.
  scene.planes.emplace_back(eyes + Eigen::Vector3d(0, 0, -600), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 3.0,
                            12, 70, 30);
  return scene;
}

}  // namespace headkit::vision
