// SPDX-License-Identifier: MIT
// Saturating integer helpers: where a fixed-point result can overflow its 32 bits it is
// clamped to the nearest representable value instead of wrapping.
#pragma once

#include <stdint.h>

namespace headkit::fx {

inline constexpr int32_t kInt32Max = 2147483647;
inline constexpr int32_t kInt32Min = -kInt32Max - 1;

constexpr int32_t saturate_to_int32(int64_t v) {
  return v > kInt32Max ? kInt32Max : v < kInt32Min ? kInt32Min : static_cast<int32_t>(v);
}

constexpr int32_t add_saturating(int32_t a, int32_t b) { return saturate_to_int32(int64_t{a} + b); }
constexpr int32_t sub_saturating(int32_t a, int32_t b) { return saturate_to_int32(int64_t{a} - b); }
constexpr int32_t negate_saturating(int32_t a) { return saturate_to_int32(-int64_t{a}); }

// Arithmetic shift right by s >= 1 rounding to nearest (ties away from zero), for values
// whose magnitude leaves room for the rounding offset.
constexpr int64_t shift_round(int64_t v, int s) {
  const int64_t half = int64_t{1} << (s - 1);
  return v >= 0 ? (v + half) >> s : -((-v + half) >> s);
}

// Signed division rounding to nearest (ties away from zero); d != 0.
constexpr int64_t divide_round(int64_t n, int64_t d) {
  const bool negative = (n < 0) != (d < 0);
  const uint64_t un = n < 0 ? uint64_t(0) - uint64_t(n) : uint64_t(n);
  const uint64_t ud = d < 0 ? uint64_t(0) - uint64_t(d) : uint64_t(d);
  const uint64_t q = (un + ud / 2) / ud;
  return negative ? -static_cast<int64_t>(q) : static_cast<int64_t>(q);
}

}  // namespace headkit::fx
