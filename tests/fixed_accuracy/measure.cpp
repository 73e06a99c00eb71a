// SPDX-License-Identifier: MIT
#include "measure.hpp"

#include <cmath>
#include <random>

#include "headkit/headkit.hpp"
#include "headkit/shared/fixed_math.hpp"
#include "headkit/shared/head_fixed.hpp"
#include "headkit/shared/pi.hpp"

namespace headkit::accuracy {
namespace {

using long_double = long double;
constexpr long_double kPiL = kPi_l;

long_double angle_rad(fx::Angle a) { return static_cast<long_double>(a.signed_steps()) * (2 * kPiL / 4294967296.0L); }

// Smallest difference of two angles in radians.
double angle_error(fx::Angle a, long_double reference_rad) {
  long_double d = angle_rad(a) - reference_rad;
  d = std::remainder(d, 2 * kPiL);
  return static_cast<double>(std::fabs(d));
}

struct Worst {
  double value = 0;
  std::uint64_t samples = 0;
  void add(double e) {
    ++samples;
    if (e > value || std::isnan(e)) value = std::isnan(e) ? INFINITY : e;
  }
};

std::uint64_t count(double base, double scale) { return static_cast<std::uint64_t>(base * scale) + 1; }

fx::Vec3mm to_fixed(const Eigen::Vector3d& p) {
  return {fx::Millimetres::from_double(p.x()), fx::Millimetres::from_double(p.y()),
          fx::Millimetres::from_double(p.z())};
}
Eigen::Vector3d to_double(const fx::Vec3mm& p) { return {p.x.to_double(), p.y.to_double(), p.z.to_double()}; }

// A FLANGE point in front of the head, range_mm from the tilt axis, within `spread_deg`.
Eigen::Vector3d point_in_view(std::mt19937_64& rng, double min_mm, double max_mm, double spread_deg) {
  std::uniform_real_distribution<double> range(min_mm, max_mm), angle(-spread_deg, spread_deg);
  const double r = range(rng), yaw = deg_to_rad(angle(rng)), pitch = deg_to_rad(angle(rng));
  return {r * std::sin(yaw) * std::cos(pitch), report::kNeckOffset_mm - r * std::sin(pitch),
          r * std::cos(yaw) * std::cos(pitch)};
}

}  // namespace

std::vector<Measurement> measure_functions(double scale) {
  std::vector<Measurement> out;
  std::mt19937_64 rng(3);
  {
    // Every 16-bit angle, each with random low bits, then dense random over the turn.
    Worst sin_w, cos_w;
    std::uniform_int_distribution<std::uint32_t> low(0, 0xFFFF), any;
    auto check = [&](std::uint32_t bam) {
      const fx::SinCos sc = fx::sincos(fx::Angle{bam});
      const long_double a = static_cast<long_double>(bam) * (2 * kPiL / 4294967296.0L);
      sin_w.add(static_cast<double>(std::fabs(sc.sin.raw / 1073741824.0L - std::sin(a))));
      cos_w.add(static_cast<double>(std::fabs(sc.cos.raw / 1073741824.0L - std::cos(a))));
    };
    for (std::uint32_t k = 0; k < 65536; ++k) {
      check(k << 16);
      for (int j = 0; j < static_cast<int>(8 * scale) + 1; ++j) check((k << 16) | low(rng));
    }
    for (std::uint64_t i = 0; i < count(2e6, scale); ++i) check(any(rng));
    out.push_back(
        {"sin", "all 2^16 coarse angles x random low bits, + random 32-bit", sin_w.samples, sin_w.value, "", 2e-9});
    out.push_back({"cos", "as sin", cos_w.samples, cos_w.value, "", 2e-9});
  }
  {
    // Random directions at magnitudes from 1 to 2^31, plus the axes and diagonals.
    Worst w;
    std::uniform_int_distribution<int> bits(1, 31);
    std::uniform_int_distribution<std::int64_t> any(-2147483648LL, 2147483647LL);
    for (std::uint64_t i = 0; i < count(3e6, scale); ++i) {
      // A random int32 shifted down to b bits of magnitude, independently for y and x.
      const std::int32_t y = static_cast<std::int32_t>(any(rng) >> (31 - bits(rng)));
      const std::int32_t x = static_cast<std::int32_t>(any(rng) >> (31 - bits(rng)));
      if (x == 0 && y == 0) continue;
      w.add(angle_error(fx::atan2(y, x), std::atan2(static_cast<long_double>(y), static_cast<long_double>(x))));
    }
    for (std::int32_t m : {1, 7, 1000, 65536, 2147483647}) {
      for (std::int32_t sy : {-1, 0, 1}) {
        for (std::int32_t sx : {-1, 0, 1}) {
          if (sx == 0 && sy == 0) continue;
          w.add(angle_error(fx::atan2(sy * m, sx * m),
                            std::atan2(static_cast<long_double>(sy) * m, static_cast<long_double>(sx) * m)));
        }
      }
    }
    w.add(angle_error(fx::atan2(-2147483647 - 1, -2147483647 - 1), std::atan2(-2147483648.0L, -2147483648.0L)));
    out.push_back(
        {"atan2", "random (y, x) of 1 to 31 bits each, axes, diagonals, INT32_MIN", w.samples, w.value, "rad", 5e-9});
  }
  {
    // Every 16-bit Q30 sine (k * 2^15) and random Q30 values.
    Worst w;
    std::uniform_int_distribution<std::int32_t> any(-(1 << 30), 1 << 30);
    auto check = [&](std::int32_t s) {
      w.add(angle_error(fx::asin(fx::Q30::from_raw(s)), std::asin(s / 1073741824.0L)));
    };
    for (std::int32_t k = -32768; k <= 32768; ++k) check(k * 32768);
    for (std::uint64_t i = 0; i < count(2e6, scale); ++i) check(any(rng));
    out.push_back({"asin", "every 16-bit Q30 sine in [-1, 1], + random", w.samples, w.value, "rad", 5e-9});
  }
  {
    // isqrt: exact. Error counted as (result - floor(sqrt)) in integer steps.
    Worst w;
    std::uniform_int_distribution<std::uint64_t> any;
    auto check = [&](std::uint64_t v) {
      const std::uint64_t r = fx::isqrt_floor(v);
      const bool exact = r * r <= v && (r + 1 > 0xFFFFFFFFull || (r + 1) * (r + 1) > v);
      w.add(exact ? 0.0 : 1.0);
    };
    for (std::uint64_t v = 0; v < 65536; ++v) check(v);
    for (std::uint64_t i = 0; i < count(1e6, scale); ++i) check(any(rng) >> (i % 64));
    check(~0ull);
    out.push_back({"isqrt", "every 16-bit value, + random 0 to 64 bits", w.samples, w.value, "steps", 0});
  }
  {
    // reciprocal: Q16 in, Q30 out, over [0.5, 32767]; error in output LSBs.
    Worst w;
    std::uniform_real_distribution<double> v(0.5, 32767);
    for (std::uint64_t i = 0; i < count(1e6, scale); ++i) {
      const auto x = fx::Millimetres::from_double(v(rng));
      const auto r = fx::reciprocal<24, fx::unit::Ratio>(x);
      const long_double exact = (1.0L / (x.raw / 65536.0L)) * 16777216.0L;
      w.add(static_cast<double>(std::fabs(r.raw - exact)));
    }
    out.push_back({"reciprocal", "Q16 in [0.5, 32767] to Q24", w.samples, w.value, "LSB", 0.5});
  }
  return out;
}

std::vector<Measurement> measure_head(double scale) {
  std::vector<Measurement> out;
  std::mt19937_64 rng(5);
  const HeadGeometry head;
  const Intrinsics camera;
  const fx::HeadGeometry fhead = fx::HeadGeometry::report();
  const fx::Camera fcam = fx::Camera::report();
  {
    // Fixation from 0.4 m to 5 m across +-35 deg: reproject the fixed angles through the
    // double chain; how far from the centre does the point land?
    Worst px, deg;
    for (std::uint64_t i = 0; i < count(3e5, scale); ++i) {
      const Eigen::Vector3d p = point_in_view(rng, 400, 5000, 35);
      const fx::Vec3mm fp = to_fixed(p);
      const Point<Flange> exact_p(to_double(fp));  // the same point the firmware sees
      fx::HeadAngles fa;
      if (fx::fixate(fhead, fp, fa) != fx::Status::ok) {
        px.add(INFINITY);
        continue;
      }
      for (Eye eye : {Eye::left, Eye::right}) {
        const RigidTransform cam = cam_pos_transform(head, eye, fa.alt.to_radians(), fa.az(eye).to_radians());
        const Pixel at = camera.project(cam.inverse().apply(exact_p.vector()));
        px.add((at - Pixel(255, 255)).norm());
      }
      const HeadAngles da = fixate(head, exact_p);
      deg.add(std::max({std::abs(fa.alt.to_radians() - da.alt_rad), std::abs(fa.az_left.to_radians() - da.az_left_rad),
                        std::abs(fa.az_right.to_radians() - da.az_right_rad)}));
    }
    out.push_back({"fixation, reprojected", "0.4-5 m, +-35 deg, both eyes", px.samples, px.value, "px", 0.01});
    out.push_back({"fixation angles vs double", "as above", deg.samples, deg.value, "rad", 1e-5});
  }
  {
    // Projection at head angles over +-45 deg of a point in view of that eye.
    Worst w;
    std::uniform_real_distribution<double> angle(-45, 45), pixel(0, 511), depth(400, 5000);
    for (std::uint64_t i = 0; i < count(3e5, scale); ++i) {
      const Eye eye = i % 2 ? Eye::left : Eye::right;
      const fx::Angle alt = fx::Angle::from_degrees(angle(rng)), az = fx::Angle::from_degrees(angle(rng));
      const RigidTransform cam = cam_pos_transform(head, eye, alt.to_radians(), az.to_radians());
      const Eigen::Vector3d p = cam.apply(camera.ray_through({pixel(rng), pixel(rng)}) * depth(rng));
      const fx::Vec3mm fp = to_fixed(p);
      fx::Pixel fpx;
      if (fx::project(fhead, fcam, eye, alt, az, fp, fpx) != fx::Status::ok) {
        w.add(INFINITY);
        continue;
      }
      const Pixel exact = camera.project(cam.inverse().apply(to_double(fp)));
      w.add(std::hypot(fpx.x.to_double() - exact.x(), fpx.y.to_double() - exact.y()));
    }
    out.push_back({"projection", "head +-45 deg, whole image, 0.4-5 m", w.samples, w.value, "px", 0.01});
  }
  {
    // The atan model both ways, every 16-bit step across the field of view (+-16 deg).
    Worst to_px_x, to_px_y, to_angle_x, to_angle_y;
    const double half_fov = deg_to_rad(16);
    for (std::int32_t k = -32768; k < 32768; ++k) {
      const fx::Angle a = fx::Angle::from_radians(half_fov * k / 32768.0);
      const double a_exact = a.to_radians();
      to_px_x.add(std::abs(fx::x_offset_of_angle(fcam, a).to_double() - camera.x_offset_px_of_angle(a_exact)));
      to_px_y.add(std::abs(fx::y_offset_of_angle(fcam, a).to_double() - camera.y_offset_px_of_angle(a_exact)));
      const fx::Pixels off = fx::Pixels::from_raw(k * 512);  // -256 .. 256 px in 1/128 px steps
      to_angle_x.add(
          std::abs(fx::angle_of_x_offset(fcam, off).to_radians() - camera.angle_of_x_offset(off.to_double())) *
          camera.focal_px);
      to_angle_y.add(
          std::abs(fx::angle_of_y_offset(fcam, off).to_radians() - camera.angle_of_y_offset(off.to_double())) *
          camera.focal_px * camera.aspect);
    }
    out.push_back(
        {"angle -> pixel x (f tan a)", "every 16-bit step of +-16 deg", to_px_x.samples, to_px_x.value, "px", 0.005});
    out.push_back({"angle -> pixel y (f s tan a)", "as above", to_px_y.samples, to_px_y.value, "px", 0.005});
    out.push_back({"pixel -> angle x", "every 1/128 px of +-256 px, error as px", to_angle_x.samples, to_angle_x.value,
                   "px", 0.005});
    out.push_back({"pixel -> angle y", "as above", to_angle_y.samples, to_angle_y.value, "px", 0.005});
  }
  {
    // Centring a pixel (a distant point) against the host's exact centring.
    Worst w;
    std::uniform_real_distribution<double> angle(-40, 40), pixel(0, 511);
    for (std::uint64_t i = 0; i < count(2e5, scale); ++i) {
      const fx::Angle alt = fx::Angle::from_degrees(angle(rng)), az = fx::Angle::from_degrees(angle(rng));
      const fx::Pixel px{fx::Pixels::from_double(pixel(rng)), fx::Pixels::from_double(pixel(rng))};
      fx::Angle new_alt, new_az;
      fx::centre_pixel(fcam, alt, az, px, new_alt, new_az);
      const EyeAngles exact = centre_pixel(head, camera, Eye::left, {alt.to_radians(), az.to_radians()},
                                           {px.x.to_double(), px.y.to_double()});
      w.add(std::max(std::abs(new_alt.to_radians() - exact.alt_rad), std::abs(new_az.to_radians() - exact.az_rad)) *
            camera.focal_px);
    }
    out.push_back(
        {"centre a pixel (exact move)", "head +-40 deg, whole image; error as px", w.samples, w.value, "px", 0.005});
  }
  return out;
}

}  // namespace headkit::accuracy
