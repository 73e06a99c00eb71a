// SPDX-License-Identifier: MIT
// Pins, at compile time, constants other code derives from, and proves the constexpr
// paths of shared/ evaluate in a freestanding build: a wrong table or constant fails the
// build on every target.
#include "headkit/shared/encoder.hpp"
#include "headkit/shared/fixed_math.hpp"
#include "headkit/shared/head_fixed.hpp"
#include "headkit/shared/report_constants.hpp"

namespace headkit::fx {
static_assert(report::kRightOffset_mm - report::kLeftOffset_mm > 165.09 &&
                  report::kRightOffset_mm - report::kLeftOffset_mm < 165.11,
              "baseline between the yaw axes");
static_assert(report::kAltOffset_mm < 0.0, "section 10 uses d = -ALT_OFFSET > 0");
static_assert(sin(Angle::quarter_turn()).raw == (1 << 30), "sin(pi/2) = 1");
static_assert(cos(Angle::half_turn()).raw == -(1 << 30), "cos(pi) = -1");
static_assert(sin(Angle{0}).raw == 0 && cos(Angle{0}).raw == (1 << 30), "sin 0, cos 0");
static_assert(atan2(1, 1).bam == (1u << 29), "atan2(1, 1) = pi/4");
static_assert(atan2(0, -5).bam == (1u << 31), "atan2(0, -x) = pi");
static_assert(atan2(-7, 0).bam == 0u - (1u << 30), "atan2(-y, 0) = -pi/2");
static_assert(isqrt_floor(99) == 9 && isqrt_round(99) == 10 && isqrt_floor(~0ull) == 0xFFFFFFFFu, "isqrt");
static_assert(HeadGeometry::report().neck_offset.raw == -9777971, "NECK_OFFSET -149.2 mm in Q16");
static_assert(counts_of_angle(EncoderConfig{2048, 66, 1, 1, 0}, Angle::half_turn() - Angle{1}) == 67584,
              "half a joint turn of a 2048-count encoder behind 66:1");
}  // namespace headkit::fx
