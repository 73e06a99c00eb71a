// SPDX-License-Identifier: MIT
#include "probes.hpp"

#include <math.h>

namespace headkit::probe {
namespace {
const fx::HeadGeometry kHead = fx::HeadGeometry::report();
const fx::Camera kCamera = fx::Camera::report();
}  // namespace

[[gnu::noinline]] fx::SinCos sincos(fx::Angle a) { return fx::sincos(a); }
[[gnu::noinline]] fx::Angle atan2(int32_t y, int32_t x) { return fx::atan2(y, x); }
[[gnu::noinline]] fx::Angle asin(fx::Q30 s) { return fx::asin(s); }
[[gnu::noinline]] uint32_t isqrt(uint64_t v) { return fx::isqrt_round(v); }
[[gnu::noinline]] fx::Pixels reciprocal_like(fx::Millimetres v) { return fx::reciprocal<16, fx::unit::Pixel>(v); }
[[gnu::noinline]] fx::Status fixate(const fx::Vec3mm& target, fx::HeadAngles& out) {
  return fx::fixate(kHead, target, out);
}
[[gnu::noinline]] fx::Status project(Eye eye, fx::Angle alt, fx::Angle az, const fx::Vec3mm& p, fx::Pixel& out) {
  return fx::project(kHead, kCamera, eye, alt, az, p, out);
}
[[gnu::noinline]] void centre_pixel(fx::Angle alt, fx::Angle az, const fx::Pixel& px, fx::Angle& new_alt,
                                    fx::Angle& new_az) {
  fx::centre_pixel(kCamera, alt, az, px, new_alt, new_az);
}
[[gnu::noinline]] int32_t baseline(int32_t v) {
  __asm__ volatile("" : "+r"(v));
  return v;
}

// The same section 10 and section 4 computations in float, as a floating-point firmware
// would write them (newlib's sinf/cosf/atan2f/asinf, the FPU's vsqrt).
[[gnu::noinline]] bool fixate_float(float x, float y, float z, FloatAngles& out) {
  const float d = 65.1f, neck = -149.2f;
  const float qy = y - neck, qz = z;
  const float h = sqrtf(qy * qy + qz * qz);
  if (!(h > d)) return false;
  const float alt = atan2f(-qy, qz) - asinf(d / h);
  const float forward = qz * cosf(alt) - qy * sinf(alt);
  out.alt = alt;
  out.az_left = atan2f(x + 12.7f, forward);
  out.az_right = atan2f(x - 152.4f, forward);
  return true;
}

[[gnu::noinline]] bool project_float(Eye eye, float alt, float az, float x, float y, float z, float& px, float& py) {
  const float sa = sinf(alt), ca = cosf(alt), sz = sinf(az), cz = cosf(az);
  const float eye_x = eye == Eye::left ? -12.7f : 152.4f;
  const float cx = eye_x + 34.9f * sz, cy = -149.2f - 65.1f * ca - 34.9f * cz * sa, cz_ = -65.1f * sa + 34.9f * cz * ca;
  const float vx = x - cx, vy = y - cy, vz = z - cz_;
  const float xc = cz * vx + sa * sz * vy - ca * sz * vz;
  const float yc = ca * vy + sa * vz;
  const float zc = sz * vx - sa * cz * vy + ca * cz * vz;
  if (!(zc > 0)) return false;
  const float inv = 1.0f / zc;
  px = 980.5f * xc * inv + 255.0f;
  py = 980.5f * 1.289f * yc * inv + 255.0f;
  return true;
}

}  // namespace headkit::probe
