// SPDX-License-Identifier: MIT
// The head's geometry in fixed point: what the firmware computes, bit for bit the same on
// the host (host/ compares it with its double-precision results). Report sections 6, 8,
// 10 and 4, with the section 10 point taken relative to the tilt axis (docs/conventions.md).
// Lengths Q15.16 mm, pixels Q15.16 px, angles binary, rotation entries Q1.30.
#pragma once

#include <stdint.h>

#include "headkit/shared/binary_angle.hpp"
#include "headkit/shared/eye.hpp"
#include "headkit/shared/fixed.hpp"
#include "headkit/shared/fixed_math.hpp"
#include "headkit/shared/report_constants.hpp"

namespace headkit::fx {

struct Vec3mm {
  Millimetres x, y, z;
};

struct Rotation {
  Q30 m[3][3];  // row-major
};

// A CamPos: rotation Rx(alt) Ry(az) and the lens centre, in FLANGE.
struct CamPose {
  Rotation rotation;
  Vec3mm centre;
};

struct HeadAngles {
  Angle alt, az_left, az_right;
  constexpr Angle az(Eye eye) const { return eye == Eye::left ? az_left : az_right; }
};

struct HeadGeometry {
  Millimetres neck_offset, left_offset, right_offset, alt_offset, az_offset;
  Angle max_alt, max_az;  // the aiming range: |alt| <= max_alt, |az| <= max_az

  static constexpr HeadGeometry report() {
    return {Millimetres::from_double(report::kNeckOffset_mm),
            Millimetres::from_double(report::kLeftOffset_mm),
            Millimetres::from_double(report::kRightOffset_mm),
            Millimetres::from_double(report::kAltOffset_mm),
            Millimetres::from_double(report::kAzOffset_mm),
            Angle::quarter_turn(),
            Angle::quarter_turn()};
  }
  constexpr Millimetres eye_offset(Eye eye) const { return eye == Eye::left ? left_offset : right_offset; }
};

struct Camera {
  Pixels focal;  // f
  Q30 aspect;    // s
  Pixels centre_x, centre_y;
  // Steps of binary angle per Q16 pixel raw unit, in Q24, from the report's measured
  // small-angle constants CAM_X_P_D and CAM_Y_P_D.
  uint32_t measured_steps_per_raw_px_x_q24, measured_steps_per_raw_px_y_q24;

  static constexpr uint32_t steps_per_raw_px_q24(double pixels_per_degree) {
    // 2^32 / 360 steps per degree, over pixels per degree and 2^16 raw units per pixel;
    // to the nearest (half up, and exactly: x + 0.5 can itself round up).
    const double q24 = 4294967296.0 / 360.0 / pixels_per_degree / 65536.0 * 16777216.0;
    const auto whole = static_cast<uint32_t>(q24);
    return q24 - static_cast<double>(whole) >= 0.5 ? whole + 1 : whole;
  }
  static constexpr Camera report() {
    return {Pixels::from_double(report::kFocal_px),
            Q30::from_double(report::kAspect),
            Pixels::from_double(report::kCentreX_px),
            Pixels::from_double(report::kCentreY_px),
            steps_per_raw_px_q24(report::kMeasuredPixelsPerDegX),
            steps_per_raw_px_q24(report::kMeasuredPixelsPerDegY)};
  }
};

struct Pixel {
  Pixels x, y;
};

enum class Status : uint8_t {
  ok,
  inside_altitude_circle,  // fixation: h <= d, no altitude centres the point
  too_close,               // fixation: not beyond the lens along the optic axis
  out_of_range,            // fixation: needs |alt| > max_alt or |az| > max_az (behind the head)
  behind_camera,           // projection: z <= 0 in the camera frame
};

// Section 6: CamPos of one eye from (alt, az).
CamPose cam_pose(const HeadGeometry& head, Eye eye, Angle alt, Angle az);

// Section 10: the angles that centre a FLANGE point in one eye, and in both (one shared
// altitude). On failure the outputs are left unchanged.
Status aim_eye(const HeadGeometry& head, Eye eye, const Vec3mm& target, Angle& alt, Angle& az);
Status fixate(const HeadGeometry& head, const Vec3mm& target, HeadAngles& angles);

// Section 4: a FLANGE point seen by one eye at (alt, az), in pixels.
Status project(const HeadGeometry& head, const Camera& camera, Eye eye, Angle alt, Angle az, const Vec3mm& point,
               Pixel& pixel);

// The atan model: the pixel offset from the centre at which a ray at angle a from the
// optic axis lands (f tan a in x, f s tan a in y), and back. |a| near a quarter turn saturates.
Pixels x_offset_of_angle(const Camera& camera, Angle a);
Pixels y_offset_of_angle(const Camera& camera, Angle a);
Angle angle_of_x_offset(const Camera& camera, Pixels offset);
Angle angle_of_y_offset(const Camera& camera, Pixels offset);

// The eye's new (alt, az) that bring what is seen at a pixel to the image centre, exact
// for a distant point (a direction): what the firmware does with a pixel target.
void centre_pixel(const Camera& camera, Angle alt, Angle az, const Pixel& pixel, Angle& new_alt, Angle& new_az);

// The same move by the report's small-angle constants: (d alt, d az) to add.
void centring_step_small_angle(const Camera& camera, const Pixel& pixel, Angle& d_alt, Angle& d_az);

}  // namespace headkit::fx
