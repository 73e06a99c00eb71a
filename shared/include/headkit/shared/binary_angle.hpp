// SPDX-License-Identifier: MIT
// A binary angle: 2^32 steps per turn in a uint32, so addition and subtraction wrap at a
// full turn for free and one step is 2 pi / 2^32 = 1.46e-9 rad.
#pragma once

#include <stdint.h>

namespace headkit::fx {

struct Angle {
  uint32_t bam = 0;

  static constexpr double kTwoPi = 6.283185307179586476925286766559;
  static constexpr double kStepsPerRadian = 4294967296.0 / kTwoPi;

  static constexpr Angle from_bam(uint32_t b) { return Angle{b}; }
  static constexpr Angle quarter_turn() { return Angle{uint32_t{1} << 30}; }
  static constexpr Angle half_turn() { return Angle{uint32_t{1} << 31}; }
  // Nearest step; any real angle wraps into the turn. (Host and tests; the firmware
  // keeps angles as steps.)
  static constexpr Angle from_radians(double rad) {
    double turns = rad / kTwoPi;
    turns -= static_cast<double>(static_cast<int64_t>(turns));  // keep the fractional turn
    const double steps = turns * 4294967296.0;
    const int64_t rounded = static_cast<int64_t>(steps >= 0 ? steps + 0.5 : steps - 0.5);
    return Angle{static_cast<uint32_t>(static_cast<uint64_t>(rounded))};
  }
  static constexpr Angle from_degrees(double deg) { return from_radians(deg * (kTwoPi / 360.0)); }

  // The angle as a signed count of steps, in [-2^31, 2^31): (-pi, pi] save that a half
  // turn reads as -pi.
  constexpr int32_t signed_steps() const { return static_cast<int32_t>(bam); }
  constexpr double to_radians() const { return static_cast<double>(signed_steps()) / kStepsPerRadian; }
  constexpr double to_degrees() const { return to_radians() * (360.0 / kTwoPi); }

  constexpr Angle operator+(Angle o) const { return Angle{bam + o.bam}; }
  constexpr Angle operator-(Angle o) const { return Angle{bam - o.bam}; }
  constexpr Angle operator-() const { return Angle{0u - bam}; }
  constexpr bool operator==(Angle o) const { return bam == o.bam; }
  constexpr bool operator!=(Angle o) const { return bam != o.bam; }
  // Within [-limit, +limit] of zero (the shorter way round).
  constexpr bool within(Angle limit) const {
    const int64_t s = signed_steps(), l = static_cast<int32_t>(limit.bam);
    return s >= -l && s <= l;
  }
};

}  // namespace headkit::fx
