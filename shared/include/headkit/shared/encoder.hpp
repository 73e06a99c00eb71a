// SPDX-License-Identifier: MIT
// Encoder counts <-> joint angle for one axis: a motor encoder of counts_per_motor_rev
// (after quadrature), a gearbox of gear_num : gear_den motor turns per joint turn, a sense
// and a zero. Exact rational arithmetic: counts -> angle -> counts is the identity while
// one joint turn has fewer than 2^31 counts. Per-board configuration.
#pragma once

#include <stdint.h>

#include "headkit/shared/binary_angle.hpp"

namespace headkit::fx {

struct EncoderConfig {
  int32_t counts_per_motor_rev;  // e.g. 4 x 512 lines
  int32_t gear_num;              // motor turns ...
  int32_t gear_den;              // ... per gear_den joint turns (66:1 is 66, 1)
  int32_t direction;             // +1, or -1 if positive counts turn the joint negatively
  int32_t zero_offset_counts;    // the count at joint angle 0

  // Counts per joint turn as the fraction counts_per_turn_num / gear_den.
  constexpr int64_t counts_per_turn_num() const { return int64_t{counts_per_motor_rev} * gear_num; }
  // The arithmetic below needs counts_per_motor_rev * gear_num < 2^31 and gear_den < 2^16
  // (a 4096-count encoder behind a 500:1 gearbox is 2^21), and |counts - zero| < 2^31.
  constexpr bool valid() const {
    return counts_per_motor_rev > 0 && gear_num > 0 && gear_den > 0 && gear_den < 65536 &&
           (direction == 1 || direction == -1) && counts_per_turn_num() < (int64_t{1} << 31);
  }
};

// The joint angle (within one turn) at an encoder count.
constexpr Angle angle_of_counts(const EncoderConfig& e, int32_t counts) {
  // turns = (counts - zero) * dir * den / (cpr * num); whole turns vanish in the binary angle.
  const int64_t p = e.counts_per_turn_num();
  const int64_t n = (int64_t{counts} - e.zero_offset_counts) * e.direction * e.gear_den;
  int64_t rem = n % p;
  if (rem < 0) rem += p;
  const uint64_t steps = ((uint64_t(rem) << 32) + uint64_t(p) / 2) / uint64_t(p);
  return Angle{static_cast<uint32_t>(steps)};
}

// The encoder count for a joint angle, taking the angle in (-half turn, half turn] as
// signed, rounded to the nearest count.
constexpr int32_t counts_of_angle(const EncoderConfig& e, Angle a) {
  const int64_t p = e.counts_per_turn_num();
  const int64_t d = int64_t{e.gear_den} << 32;
  const int64_t n = int64_t{a.signed_steps()} * p;
  const int64_t counts = n >= 0 ? (n + d / 2) / d : -((-n + d / 2) / d);
  return static_cast<int32_t>(counts * e.direction + e.zero_offset_counts);
}

}  // namespace headkit::fx
