// SPDX-License-Identifier: MIT
// Fixed-point numbers whose Q format and unit are part of the type:
//   Fixed<16, unit::Millimetre>  a length, raw / 2^16 mm (Q15.16: +-32767 mm, 15 nm steps)
//   Fixed<16, unit::Pixel>       a pixel coordinate or offset (Q15.16 px)
//   Fixed<30, unit::Ratio>       a dimensionless value in [-2, 2): sines, unit-vector and
//                                rotation entries (Q1.30)
// Adding or comparing values of different formats or units does not compile; products
// name their result type. Arithmetic saturates instead of wrapping.
#pragma once

#include <stdint.h>

#include "headkit/shared/saturating.hpp"

namespace headkit::fx {

namespace unit {
struct Millimetre {};
struct Pixel {};
struct Ratio {};
}  // namespace unit

template <int Frac, class Unit>
struct Fixed {
  static_assert(Frac >= 0 && Frac <= 31, "a Q format of int32");
  static constexpr int kFrac = Frac;
  using UnitTag = Unit;

  int32_t raw = 0;

  static constexpr Fixed from_raw(int32_t r) { return Fixed{r}; }
  static constexpr Fixed one() { return Fixed{int32_t{1} << Frac}; }
  // Round to nearest; out-of-range (and NaN) values saturate (NaN to 0).
  static constexpr Fixed from_double(double v) {
    const double scaled = v * static_cast<double>(int64_t{1} << Frac);
    if (!(scaled == scaled)) return Fixed{0};
    if (scaled >= 2147483647.0) return Fixed{kInt32Max};
    if (scaled <= -2147483648.0) return Fixed{kInt32Min};
    return Fixed{static_cast<int32_t>(scaled >= 0 ? scaled + 0.5 : scaled - 0.5)};
  }
  constexpr double to_double() const { return static_cast<double>(raw) / static_cast<double>(int64_t{1} << Frac); }

  constexpr Fixed operator+(Fixed o) const { return Fixed{add_saturating(raw, o.raw)}; }
  constexpr Fixed operator-(Fixed o) const { return Fixed{sub_saturating(raw, o.raw)}; }
  constexpr Fixed operator-() const { return Fixed{negate_saturating(raw)}; }
  constexpr bool operator==(Fixed o) const { return raw == o.raw; }
  constexpr bool operator!=(Fixed o) const { return raw != o.raw; }
  constexpr bool operator<(Fixed o) const { return raw < o.raw; }
  constexpr bool operator>(Fixed o) const { return raw > o.raw; }
  constexpr bool operator<=(Fixed o) const { return raw <= o.raw; }
  constexpr bool operator>=(Fixed o) const { return raw >= o.raw; }
};

using Millimetres = Fixed<16, unit::Millimetre>;
using Pixels = Fixed<16, unit::Pixel>;
using Q30 = Fixed<30, unit::Ratio>;

// a * b in the format and unit the caller names, rounded to nearest and saturated.
template <class Result, int FracA, class UnitA, int FracB, class UnitB>
constexpr Result multiply(Fixed<FracA, UnitA> a, Fixed<FracB, UnitB> b) {
  constexpr int shift = FracA + FracB - Result::kFrac;
  static_assert(shift >= 1 && shift <= 62, "the product must be narrowed by a right shift");
  return Result::from_raw(saturate_to_int32(shift_round(int64_t{a.raw} * b.raw, shift)));
}

// Length * ratio keeps the length's unit and format: the common case of scaling by a sine
// or a rotation entry.
template <int Frac, class Unit>
constexpr Fixed<Frac, Unit> scale(Fixed<Frac, Unit> v, Q30 ratio) {
  return Fixed<Frac, Unit>::from_raw(saturate_to_int32(shift_round(int64_t{v.raw} * ratio.raw, 30)));
}

// a / b as a ratio in Q30 (a, b of one format and unit); saturates; b == 0 gives the
// saturated sign of a (or 0).
template <int Frac, class Unit>
constexpr Q30 ratio(Fixed<Frac, Unit> a, Fixed<Frac, Unit> b) {
  if (b.raw == 0) return Q30::from_raw(a.raw > 0 ? kInt32Max : a.raw < 0 ? kInt32Min : 0);
  return Q30::from_raw(saturate_to_int32(divide_round(int64_t{a.raw} * (int64_t{1} << 30), b.raw)));
}

}  // namespace headkit::fx
