// SPDX-License-Identifier: MIT
// Out-of-line entry points for each measured computation, so its code size is one symbol
// (arm-none-eabi-nm -S) and its cost one call. Fixed-point probes use shared/; float
// probes are the same algorithms in single precision on the FPU, for comparison only.
#pragma once

#include "headkit/shared/head_fixed.hpp"

namespace headkit::probe {

struct FloatAngles {
  float alt, az_left, az_right;
};

fx::SinCos sincos(fx::Angle a);
fx::Angle atan2(int32_t y, int32_t x);
fx::Angle asin(fx::Q30 s);
uint32_t isqrt(uint64_t v);
fx::Pixels reciprocal_like(fx::Millimetres v);
fx::Status fixate(const fx::Vec3mm& target, fx::HeadAngles& out);
fx::Status project(Eye eye, fx::Angle alt, fx::Angle az, const fx::Vec3mm& p, fx::Pixel& out);
void centre_pixel(fx::Angle alt, fx::Angle az, const fx::Pixel& px, fx::Angle& new_alt, fx::Angle& new_az);
int32_t baseline(int32_t v);  // the loop and call overhead alone

bool fixate_float(float x, float y, float z, FloatAngles& out);
bool project_float(Eye eye, float alt, float az, float x, float y, float z, float& px, float& py);

}  // namespace headkit::probe
