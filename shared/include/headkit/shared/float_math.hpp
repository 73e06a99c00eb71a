// SPDX-License-Identifier: MIT
// The few float functions the freestanding layers need, without libm (shared/ links no C
// library, which tests/golden/run_golden_qemu.sh checks with arm-none-eabi-nm -u).
#pragma once

#include <stdint.h>

namespace headkit::fx {

constexpr float abs_f(float v) { return v < 0 ? -v : v; }

// Square root: 0 for v <= 0 and for NaN; +inf for +inf. A bit-level first guess (the
// exponent halved) and four Newton steps: within 2 ulp over the float range, and
// constexpr (C++17 with __builtin_bit_cast, GCC >= 11 and Clang).
constexpr float sqrt_f(float v) {
  if (!(v > 0)) return 0.0f;
  if (v > 3.4e38f) return v;  // +inf (or the largest finite, whose root the guess overflows)
  const uint32_t bits = __builtin_bit_cast(uint32_t, v);
  float r = __builtin_bit_cast(float, (bits >> 1) + 0x1FBD1DF5u);
  for (int i = 0; i < 4; ++i) r = 0.5f * (r + v / r);
  return r;
}

}  // namespace headkit::fx
