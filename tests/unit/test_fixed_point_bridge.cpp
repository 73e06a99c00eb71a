// SPDX-License-Identifier: MIT
// The host's door to the firmware's fixed-point code.
#include "test_support.hpp"

namespace headkit {
namespace {

TEST(FixedPointBridge, FixationAgreesWithDoubleAndRunsTheSharedCode) {
  auto rng = test::make_rng(100);
  const HeadGeometry head;
  for (int i = 0; i < 2000; ++i) {
    const Point<Flange> p = test::random_fixatable_point(rng);
    const HeadAngles d = fixate(head, p), f = fixate_fixed(head, p);
    ASSERT_NEAR(f.alt_rad, d.alt_rad, 1e-6);
    ASSERT_NEAR(f.az_left_rad, d.az_left_rad, 1e-6);
    ASSERT_NEAR(f.az_right_rad, d.az_right_rad, 1e-6);
    // Exactly what fx::fixate gives on the converted inputs.
    fx::HeadAngles raw;
    ASSERT_EQ(fx::fixate(to_fixed(head), to_fixed(p), raw), fx::Status::ok);
    ASSERT_EQ(f.alt_rad, raw.alt.to_radians());
  }
}

TEST(FixedPointBridge, ConversionsCarryTheGeometryAndRejectWhatTheFirmwareCannotHold) {
  HeadGeometry head;
  head.neck_offset_mm = -100;
  EXPECT_NEAR(to_fixed(head).neck_offset.to_double(), -100, 1e-9);
  head.alt_range = {deg_to_rad(-30), deg_to_rad(60)};
  EXPECT_THROW(to_fixed(head), InvalidArgument);
  EXPECT_THROW(to_fixed(Point<Flange>(0, std::nan(""), 1)), InvalidArgument);
  EXPECT_THROW(fixate_fixed(HeadGeometry{}, Point<Flange>(0, -149.2, 30)), Unreachable);
  EXPECT_THROW(project_fixed(HeadGeometry{}, Intrinsics{}, Eye::left, 0, 0, Point<Flange>(0, 0, -100)), BehindCamera);
  // Out-of-range lengths saturate rather than wrap.
  EXPECT_EQ(to_fixed(Point<Flange>(1e7, 0, 0)).x.raw, fx::kInt32Max);
}

}  // namespace
}  // namespace headkit
