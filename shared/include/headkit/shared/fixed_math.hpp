// SPDX-License-Identifier: MIT
// Fixed-point elementary functions, integer-only (no libm, no floating point), constexpr,
// bit-identical on every target. Worst-case errors against long-double references,
// measured exhaustively over 16-bit inputs and densely at random
// (tests/fixed_accuracy/, table in docs/fixed-point.md):
//   sin, cos      7.1e-10          (goal 2e-9; Q30 output, LSB 9.3e-10)
//   atan2         1.45e-9 rad      (goal 5e-9; binary-angle output, LSB 1.46e-9 rad)
//   asin          1.9e-9 rad       over all of [-1, 1]
//   isqrt         exact (floor, or nearest)
//   reciprocal    0.5 LSB          (correctly rounded)
#pragma once

#include <stdint.h>

#include "headkit/shared/binary_angle.hpp"
#include "headkit/shared/detail/tables.hpp"
#include "headkit/shared/fixed.hpp"

namespace headkit::fx {

struct SinCos {
  Q30 sin;
  Q30 cos;
};

// sin and cos of a binary angle, Q30. A table of 257 sines per quarter turn (Q31) and the
// angle addition formula with sin d ~ d - d^3/6, cos d ~ 1 - d^2/2 + d^4/24 over the
// remaining d < 2 pi / 1024 (truncation below 1e-13).
constexpr SinCos sincos(Angle a) {
  const uint32_t quadrant = a.bam >> 30;
  const uint32_t within = a.bam & 0x3FFFFFFFu;
  const uint32_t index = within >> 22;
  const uint32_t fraction = within & 0x3FFFFFu;
  // d in Q38 rad: fraction * (2 pi / 2^32) * 2^38, the constant 2 pi * 2^6 held in Q32.
  constexpr uint64_t kStepToQ38InQ32 = 1727108826179ull;  // round(2 pi * 64 * 2^32)
  const uint64_t d = (fraction * kStepToQ38InQ32) >> 32;  // Q38, < 1.7e9
  const uint64_t d2 = (d * d) >> 38;                      // Q38, < 3.7e-5
  const uint64_t d3 = (d2 * d) >> 38;
  const uint64_t d4 = (d2 * d2) >> 38;
  const int64_t sin_d = static_cast<int64_t>(d - (d3 + 3) / 6);                      // Q38
  const int64_t one_minus_cos_d = static_cast<int64_t>((d2 >> 1) - (d4 + 12) / 24);  // Q38
  const int64_t s = detail::kSinQ31[index];                                          // Q31
  const int64_t c = detail::kSinQ31[256 - index];                                    // Q31
  // sin(p + d) = s - s (1 - cos d) + c sin d and cos(p + d) = c - c (1 - cos d) - s sin d,
  // summed in Q62 (every term fits 63 bits), then rounded to Q30.
  const int64_t sin_q62 = (s << 31) - ((s * one_minus_cos_d) >> 7) + ((c * sin_d) >> 7);
  const int64_t cos_q62 = (c << 31) - ((c * one_minus_cos_d) >> 7) - ((s * sin_d) >> 7);
  const int32_t sp = static_cast<int32_t>((sin_q62 + (int64_t{1} << 31)) >> 32);
  const int32_t cp = static_cast<int32_t>((cos_q62 + (int64_t{1} << 31)) >> 32);
  switch (quadrant) {
    case 0: return {Q30::from_raw(sp), Q30::from_raw(cp)};
    case 1: return {Q30::from_raw(cp), Q30::from_raw(-sp)};
    case 2: return {Q30::from_raw(-sp), Q30::from_raw(-cp)};
    default: return {Q30::from_raw(-cp), Q30::from_raw(sp)};
  }
}
constexpr Q30 sin(Angle a) { return sincos(a).sin; }
constexpr Q30 cos(Angle a) { return sincos(a).cos; }

// Number of leading zero bits of a nonzero 64-bit value (portable constexpr form).
constexpr int leading_zeros(uint64_t v) {
  int n = 0;
  for (int step = 32; step > 0; step >>= 1) {
    if ((v >> (64 - step)) == 0) {
      n += step;
      v <<= step;
    }
  }
  return n;
}

// atan2(y, x) as a binary angle, for integers of any common scale; (0, 0) gives 0.
// Octant reduction, a 257-entry table of atan(i/256), and the exact identity
// atan2(y, x) = atan(t0) + atan((y - t0 x) / (x + t0 y)) with t0 = i/256, whose remainder
// u < 1/256 takes atan(u) ~ u - u^3/3 + u^5/5 (truncation below 1e-15).
constexpr Angle atan2(int32_t y, int32_t x) {
  if (x == 0 && y == 0) return Angle{0};
  uint64_t ax = x < 0 ? uint64_t(0) - uint64_t(int64_t{x}) : uint64_t(x);
  uint64_t ay = y < 0 ? uint64_t(0) - uint64_t(int64_t{y}) : uint64_t(y);
  const bool swapped = ay > ax;
  if (swapped) {
    const uint64_t t = ax;
    ax = ay;
    ay = t;
  }
  // Scale both so the larger has its top bit at bit 30: the ratio is unchanged and the
  // arithmetic below keeps ~32 significant bits however small the inputs are.
  const int shift = leading_zeros(ax) - 33;
  if (shift > 0) {
    ax <<= shift;
    ay <<= shift;
  } else if (shift < 0) {
    ax >>= -shift;
    ay >>= -shift;
  }
  const uint64_t index = (ay << 8) / ax;              // floor(256 t), 0..256
  const uint64_t big_x = (ax << 8) + index * ay;      // 256 (x + t0 y), < 2^40
  const uint64_t big_y = (ay << 8) - index * ax;      // 256 (y - t0 x), < 2^31
  const uint64_t u = (big_y << 32) / (big_x >> 8);    // Q40, < 2^32
  const uint64_t u2 = (u * u) >> 40;                  // Q40
  const uint64_t u3 = (u2 * u) >> 40;                 // Q40
  const uint64_t u5 = (u3 * u2) >> 40;                // Q40
  const uint64_t atan_u = u - (u3 + 1) / 3 + u5 / 5;  // Q40 rad, < 2^32
  constexpr uint64_t kStepsPerRadian = 683565276;     // round(2^32 / (2 pi))
  const uint32_t rest = static_cast<uint32_t>((atan_u * kStepsPerRadian + (uint64_t{1} << 39)) >> 40);
  uint32_t angle = detail::kAtanBam[index] + rest;   // first octant
  if (swapped) angle = (uint32_t{1} << 30) - angle;  // pi/2 - angle
  if (x < 0) angle = (uint32_t{1} << 31) - angle;    // pi - angle
  if (y < 0) angle = 0u - angle;                     // -angle
  return Angle{angle};
}

// floor(sqrt(v)).
constexpr uint32_t isqrt_floor(uint64_t v) {
  uint64_t result = 0;
  uint64_t bit = uint64_t{1} << 62;
  while (bit > v) bit >>= 2;
  while (bit != 0) {
    if (v >= result + bit) {
      v -= result + bit;
      result = (result >> 1) + bit;
    } else {
      result >>= 1;
    }
    bit >>= 2;
  }
  return static_cast<uint32_t>(result);
}

// sqrt(v) rounded to nearest.
constexpr uint32_t isqrt_round(uint64_t v) {
  const uint32_t r = isqrt_floor(v);
  // (r + 1/2)^2 = r^2 + r + 1/4: round up when v - r^2 > r.
  return v - uint64_t{r} * r > r ? r + 1 : r;
}

// sqrt of a nonnegative fixed-point value, same format; a negative value gives 0.
template <int Frac, class Unit>
constexpr Fixed<Frac, Unit> sqrt(Fixed<Frac, Unit> v) {
  if (v.raw <= 0) return Fixed<Frac, Unit>::from_raw(0);
  return Fixed<Frac, Unit>::from_raw(static_cast<int32_t>(isqrt_round(uint64_t(v.raw) << Frac)));
}

// |(a, b)| in the format of a and b, rounded; saturates.
template <int Frac, class Unit>
constexpr Fixed<Frac, Unit> hypot(Fixed<Frac, Unit> a, Fixed<Frac, Unit> b) {
  const uint64_t s = uint64_t(int64_t{a.raw} * a.raw) + uint64_t(int64_t{b.raw} * b.raw);
  const uint32_t r = isqrt_round(s);
  return Fixed<Frac, Unit>::from_raw(r > uint32_t(kInt32Max) ? kInt32Max : static_cast<int32_t>(r));
}

// asin(s) of a Q30 sine, as atan2(s, sqrt(1 - s^2)); |s| > 1 saturates to +-pi/2.
constexpr Angle asin(Q30 s) {
  constexpr int32_t kOne = int32_t{1} << 30;
  if (s.raw >= kOne) return Angle::quarter_turn();
  if (s.raw <= -kOne) return -Angle::quarter_turn();
  const uint64_t c2 = (uint64_t{1} << 60) - uint64_t(int64_t{s.raw} * s.raw);
  return atan2(s.raw, static_cast<int32_t>(isqrt_round(c2)));
}

// 1 / v: v in Q(FracIn), result in Q(FracOut), correctly rounded; saturates (v == 0 gives
// the saturated value of v's sign, or the maximum).
template <int FracOut, class UnitOut, int FracIn, class UnitIn>
constexpr Fixed<FracOut, UnitOut> reciprocal(Fixed<FracIn, UnitIn> v) {
  static_assert(FracIn + FracOut <= 62, "1 / v must fit the 64-bit numerator");
  if (v.raw == 0) return Fixed<FracOut, UnitOut>::from_raw(kInt32Max);
  return Fixed<FracOut, UnitOut>::from_raw(saturate_to_int32(divide_round(int64_t{1} << (FracIn + FracOut), v.raw)));
}

}  // namespace headkit::fx
