// SPDX-License-Identifier: MIT
#include "headkit/fixed_point.hpp"

#include <cmath>
#include <sstream>

#include "headkit/error.hpp"

namespace headkit {
namespace {

fx::Angle symmetric_limit(const AngleRange& range, const char* axis) {
  if (std::abs(range.min_rad + range.max_rad) > 1e-12) {
    throw InvalidArgument(std::string("the fixed-point head needs a symmetric ") + axis + " range, not [" +
                          std::to_string(rad_to_deg(range.min_rad)) + ", " + std::to_string(rad_to_deg(range.max_rad)) +
                          "] deg");
  }
  return fx::Angle::from_radians(range.max_rad);
}

const char* reason(fx::Status s) {
  switch (s) {
    case fx::Status::ok: return "ok";
    case fx::Status::inside_altitude_circle: return "inside the altitude-offset circle";
    case fx::Status::too_close: return "not beyond the lens along the optic axis";
    case fx::Status::out_of_range: return "needs angles outside the axes' range (behind the head)";
    case fx::Status::behind_camera: return "at or behind the lens plane";
  }
  return "?";
}

}  // namespace

fx::HeadGeometry to_fixed(const HeadGeometry& head) {
  head.validate();
  fx::HeadGeometry f;
  f.neck_offset = fx::Millimetres::from_double(head.neck_offset_mm);
  f.left_offset = fx::Millimetres::from_double(head.left_offset_mm);
  f.right_offset = fx::Millimetres::from_double(head.right_offset_mm);
  f.alt_offset = fx::Millimetres::from_double(head.alt_offset_mm);
  f.az_offset = fx::Millimetres::from_double(head.az_offset_mm);
  // A quarter turn is the largest range (the binary angle's +pi/2 is exact).
  f.max_alt = symmetric_limit(head.alt_range, "altitude");
  f.max_az = symmetric_limit(head.az_range, "azimuth");
  return f;
}

fx::Camera to_fixed(const Intrinsics& c) {
  c.validate();
  return {fx::Pixels::from_double(c.focal_px),
          fx::Q30::from_double(c.aspect),
          fx::Pixels::from_double(c.centre_x_px),
          fx::Pixels::from_double(c.centre_y_px),
          fx::Camera::steps_per_raw_px_q24(c.measured_pixels_per_deg_x),
          fx::Camera::steps_per_raw_px_q24(c.measured_pixels_per_deg_y)};
}

fx::Vec3mm to_fixed(const Point<Flange>& p) {
  if (!p.vector().allFinite()) throw InvalidArgument("the point has a non-finite coordinate");
  return {fx::Millimetres::from_double(p.x()), fx::Millimetres::from_double(p.y()),
          fx::Millimetres::from_double(p.z())};
}

Point<Flange> from_fixed(const fx::Vec3mm& p) { return {p.x.to_double(), p.y.to_double(), p.z.to_double()}; }

HeadAngles from_fixed(const fx::HeadAngles& a) {
  return {a.alt.to_radians(), a.az_left.to_radians(), a.az_right.to_radians()};
}

Pixel from_fixed(const fx::Pixel& p) { return {p.x.to_double(), p.y.to_double()}; }

HeadAngles fixate_fixed(const HeadGeometry& head, const Point<Flange>& target) {
  fx::HeadAngles a;
  const fx::Status s = fx::fixate(to_fixed(head), to_fixed(target), a);
  if (s != fx::Status::ok) {
    std::ostringstream msg;
    msg << "fixed point: cannot fixate FLANGE point (" << target.x() << ", " << target.y() << ", " << target.z()
        << ") mm: " << reason(s);
    throw Unreachable(msg.str());
  }
  return from_fixed(a);
}

Pixel project_fixed(const HeadGeometry& head, const Intrinsics& camera, Eye eye, double alt_rad, double az_rad,
                    const Point<Flange>& point) {
  fx::Pixel px;
  const fx::Status s = fx::project(to_fixed(head), to_fixed(camera), eye, fx::Angle::from_radians(alt_rad),
                                   fx::Angle::from_radians(az_rad), to_fixed(point), px);
  if (s != fx::Status::ok) throw BehindCamera(std::string("fixed point: the point is ") + reason(s));
  return from_fixed(px);
}

}  // namespace headkit
