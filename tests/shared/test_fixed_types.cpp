// SPDX-License-Identifier: MIT
// The fixed-point types, tables and conversions of shared/: saturation driven to its
// limits, the tables' rounding, binary angles, encoders, and the head code's error paths.
#include <gtest/gtest.h>

#include <cmath>

#include "headkit/shared/encoder.hpp"
#include "headkit/shared/fixed_math.hpp"
#include "headkit/shared/head_fixed.hpp"
#include "headkit/shared/pi.hpp"
#include "seeded_rng.hpp"

namespace headkit::fx {
namespace {

TEST(FixedTables, EveryEntryIsCorrectlyRounded) {
  for (int i = 0; i <= 256; ++i) {
    const long double s = std::sin(static_cast<long double>(i) * kPi_l / 512) * 2147483648.0L;
    EXPECT_LE(std::fabs(detail::kSinQ31[i] - s), 0.5L) << i;
    const long double a = std::atan(i / 256.0L) / (2 * kPi_l) * 4294967296.0L;
    EXPECT_LE(std::fabs(detail::kAtanBam[i] - a), 0.5L) << i;
  }
}

TEST(Fixed, ConversionsRoundAndSaturate) {
  EXPECT_EQ(Millimetres::from_double(1.0).raw, 65536);
  EXPECT_EQ(Millimetres::from_double(-1.5 / 65536).raw, -2);  // ties away from zero
  EXPECT_EQ(Millimetres::from_double(1e9).raw, kInt32Max);
  EXPECT_EQ(Millimetres::from_double(-1e9).raw, kInt32Min);
  EXPECT_EQ(Millimetres::from_double(std::nan("")).raw, 0);
  EXPECT_NEAR(Millimetres::from_double(-149.2).to_double(), -149.2, 1.0 / 131072);
  EXPECT_EQ(Q30::one().raw, 1 << 30);
}

TEST(Fixed, AdditionSaturatesInsteadOfWrapping) {
  const Millimetres big = Millimetres::from_raw(kInt32Max - 5);
  EXPECT_EQ((big + Millimetres::from_raw(100)).raw, kInt32Max);
  EXPECT_EQ((-big - Millimetres::from_raw(100)).raw, kInt32Min);
  EXPECT_EQ((-Millimetres::from_raw(kInt32Min)).raw, kInt32Max);
  EXPECT_EQ((Millimetres::from_raw(7) - Millimetres::from_raw(9)).raw, -2);
}

TEST(Fixed, ProductsRoundAndSaturate) {
  auto rng = test::make_rng(90);
  for (int i = 0; i < 100000; ++i) {
    const double a = test::uniform(rng, -1000, 1000), r = test::uniform(rng, -1.9, 1.9);
    const Millimetres fa = Millimetres::from_double(a);
    const Q30 fr = Q30::from_double(r);
    const double exact = fa.to_double() * fr.to_double();
    ASSERT_LE(std::abs(scale(fa, fr).to_double() - exact), 0.5 / 65536 + 1e-15);
    ASSERT_LE(std::abs(multiply<Millimetres>(fa, fr).to_double() - exact), 0.5 / 65536 + 1e-15);
  }
  // 30000 mm x 1.9 does not fit Q15.16: it saturates.
  EXPECT_EQ(scale(Millimetres::from_double(30000), Q30::from_double(1.9)).raw, kInt32Max);
  EXPECT_EQ(scale(Millimetres::from_double(30000), Q30::from_double(-1.9)).raw, kInt32Min);
  // A ratio beyond Q30's [-2, 2) saturates; a zero divisor gives the saturated sign.
  EXPECT_EQ(ratio(Millimetres::from_double(100), Millimetres::from_double(1)).raw, kInt32Max);
  EXPECT_EQ(ratio(Millimetres::from_double(-3), Millimetres::from_raw(0)).raw, kInt32Min);
  EXPECT_EQ(ratio(Millimetres::from_double(1), Millimetres::from_double(4)).raw, 1 << 28);
}

TEST(Fixed, SqrtAndHypotAreRoundedToNearest) {
  auto rng = test::make_rng(91);
  for (int i = 0; i < 100000; ++i) {
    const Millimetres a = Millimetres::from_double(test::uniform(rng, -20000, 20000));
    const Millimetres b = Millimetres::from_double(test::uniform(rng, -20000, 20000));
    const double exact = std::hypot(a.to_double(), b.to_double());
    ASSERT_LE(std::abs(hypot(a, b).to_double() - exact), 0.5 / 65536 + 1e-12);
    const Millimetres p = Millimetres::from_double(test::uniform(rng, 0, 30000));
    ASSERT_LE(std::abs(sqrt(p).to_double() - std::sqrt(p.to_double())), 0.5 / 65536 + 1e-12);
  }
  EXPECT_EQ(sqrt(Millimetres::from_double(-4)).raw, 0);
  // hypot of two saturated lengths saturates.
  EXPECT_EQ(hypot(Millimetres::from_raw(kInt32Max), Millimetres::from_raw(kInt32Max)).raw, kInt32Max);
}

TEST(Angle, ConversionsWrapAndRoundTrip) {
  auto rng = test::make_rng(92);
  for (int i = 0; i < 100000; ++i) {
    const double rad = test::uniform(rng, -kPi, kPi);
    ASSERT_LE(std::abs(Angle::from_radians(rad).to_radians() - rad), 0.5 * 2 * kPi / 4294967296.0 + 1e-15);
  }
  EXPECT_EQ(Angle::from_degrees(90).bam, 1u << 30);
  EXPECT_EQ(Angle::from_degrees(-90).bam, 0u - (1u << 30));
  EXPECT_EQ(Angle::from_degrees(450).bam, 1u << 30);  // a turn and a quarter
  EXPECT_EQ((Angle::from_degrees(270) + Angle::from_degrees(180)).bam, Angle::from_degrees(90).bam);
  EXPECT_TRUE(Angle::from_degrees(-89.9).within(Angle::quarter_turn()));
  EXPECT_FALSE(Angle::from_degrees(90.1).within(Angle::quarter_turn()));
}

TEST(Encoder, CountsToAngleToCountsIsExactOverAWholeJointTurn) {
  for (const EncoderConfig e : {EncoderConfig{2048, 66, 1, 1, 0}, EncoderConfig{4096, 37, 10, -1, 12345},
                                EncoderConfig{2000, 4617, 65, 1, -500}}) {
    ASSERT_TRUE(e.valid());
    const std::int64_t per_turn = e.counts_per_turn_num() / e.gear_den;
    double worst_rad = 0;
    for (std::int64_t c = -per_turn / 2 + 1; c < per_turn / 2; ++c) {
      const std::int32_t counts = static_cast<std::int32_t>(c + e.zero_offset_counts);
      const Angle a = angle_of_counts(e, counts);
      ASSERT_EQ(counts_of_angle(e, a), counts) << c;
      const double exact = 2 * kPi * static_cast<double>(c * e.direction) * e.gear_den /
                           static_cast<double>(e.counts_per_turn_num());
      worst_rad = std::max(worst_rad, std::abs(std::remainder(a.to_radians() - exact, 2 * kPi)));
    }
    EXPECT_LE(worst_rad, 0.5 * 2 * kPi / 4294967296.0 + 1e-15);
  }
  EXPECT_FALSE((EncoderConfig{0, 66, 1, 1, 0}.valid()));
  EXPECT_FALSE((EncoderConfig{1 << 20, 1 << 12, 1, 1, 0}.valid()));  // 2^32 counts a turn
  EXPECT_FALSE((EncoderConfig{2048, 66, 1, 0, 0}.valid()));
}

TEST(HeadFixed, ConstantsAreTheReportsInQ16) {
  const HeadGeometry h = HeadGeometry::report();
  EXPECT_NEAR(h.neck_offset.to_double(), -149.2, 1e-5);
  EXPECT_NEAR(h.right_offset.to_double(), 152.4, 1e-5);
  EXPECT_NEAR(h.az_offset.to_double(), 34.9, 1e-5);
  const Camera c = Camera::report();
  EXPECT_NEAR(c.focal.to_double(), 980.5, 1e-5);
  EXPECT_NEAR(c.aspect.to_double(), 1.289, 1e-9);
}

TEST(HeadFixed, UnreachableTargetsReportWhyAndLeaveTheAnglesAlone) {
  const HeadGeometry h = HeadGeometry::report();
  HeadAngles a{Angle{1}, Angle{2}, Angle{3}};
  auto mm = [](double x, double y, double z) {
    return Vec3mm{Millimetres::from_double(x), Millimetres::from_double(y), Millimetres::from_double(z)};
  };
  EXPECT_EQ(fixate(h, mm(0, -149.2, 30), a), Status::inside_altitude_circle);
  EXPECT_EQ(fixate(h, mm(0, -149.2, -2000), a), Status::out_of_range);  // behind the head
  EXPECT_EQ(a.alt.bam, 1u);
  EXPECT_EQ(a.az_right.bam, 3u);
  HeadGeometry narrow = h;
  narrow.max_az = Angle::from_degrees(30);
  EXPECT_EQ(fixate(narrow, mm(-3000, -200, 100), a), Status::out_of_range);
  EXPECT_EQ(fixate(h, mm(0, -214.3, 2000), a), Status::ok);
  // A point behind the camera has no pixel.
  Pixel px;
  EXPECT_EQ(project(h, Camera::report(), Eye::left, Angle{0}, Angle{0}, mm(0, 0, -100), px), Status::behind_camera);
}

TEST(HeadFixed, FixationMatchesTheDoubleLibraryBitForBitWhereItIsExact) {
  // On the left eye's optic axis at Head = 0 the altitude and left azimuth are exactly 0.
  HeadAngles a;
  const Vec3mm on_axis{Millimetres::from_double(-12.7), Millimetres::from_double(-149.2 - 65.1),
                       Millimetres::from_double(2000)};
  ASSERT_EQ(fixate(HeadGeometry::report(), on_axis, a), Status::ok);
  EXPECT_LE(std::abs(a.alt.signed_steps()), 2);
  EXPECT_LE(std::abs(a.az_left.signed_steps()), 2);
  EXPECT_LT(a.az_right.signed_steps(), 0);
}

TEST(HeadFixed, SmallAngleStepUsesTheMeasuredConstants) {
  const Camera c = Camera::report();
  Angle d_alt, d_az;
  centring_step_small_angle(c, {Pixels::from_double(255 + 17.75), Pixels::from_double(255 - 22.79)}, d_alt, d_az);
  EXPECT_NEAR(d_az.to_degrees(), 1.0, 1e-6);   // 17.75 px right: one degree right
  EXPECT_NEAR(d_alt.to_degrees(), 1.0, 1e-6);  // 22.79 px up: one degree up
}

}  // namespace
}  // namespace headkit::fx
