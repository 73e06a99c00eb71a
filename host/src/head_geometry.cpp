// SPDX-License-Identifier: MIT
#include "headkit/head_geometry.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "headkit/error.hpp"

namespace headkit {

void HeadGeometry::validate() const {
  for (double v : {neck_offset_mm, left_offset_mm, right_offset_mm, alt_offset_mm, az_offset_mm}) {
    if (!std::isfinite(v)) throw InvalidArgument("head geometry: an offset is not finite");
  }
  if (!(alt_range.min_rad < alt_range.max_rad)) throw InvalidArgument("head geometry: the altitude range is empty");
  if (!(az_range.min_rad < az_range.max_rad)) throw InvalidArgument("head geometry: the azimuth range is empty");
}

RigidTransform cam_axis_transform(const HeadGeometry& head, Eye eye) {
  return RigidTransform::translate(head.eye_offset_mm(eye), head.neck_offset_mm, 0.0);
}

RigidTransform cam_pos_transform(const HeadGeometry& head, Eye eye, double alt_rad, double az_rad) {
  // The product A9 ... A14 multiplied out: R = Rx(alt) Ry(az) and
  // t = CamAxis + Rx(alt) (AZ sin az, ALT, AZ cos az).
  const double ca = std::cos(alt_rad), sa = std::sin(alt_rad);
  const double cz = std::cos(az_rad), sz = std::sin(az_rad);
  Eigen::Matrix3d r;
  r << cz, 0, sz, sa * sz, ca, -sa * cz, -ca * sz, sa, ca * cz;
  const double lx = head.az_offset_mm * sz, ly = head.alt_offset_mm, lz = head.az_offset_mm * cz;
  const Eigen::Vector3d t(head.eye_offset_mm(eye) + lx, head.neck_offset_mm + ca * ly - sa * lz, sa * ly + ca * lz);
  return {r, t};
}

EyeAngles cam_pos_angles(const HeadGeometry& head, Eye eye, const RigidTransform& cam_pos, double tolerance_mm,
                         double tolerance) {
  const Eigen::Matrix3d& e = cam_pos.rotation();
  if (!e.allFinite() || !cam_pos.translation().allFinite()) {
    throw InvalidArgument("not a CamPos: the transform has a non-finite entry");
  }
  const EyeAngles angles{std::atan2(e(2, 1), e(1, 1)), std::atan2(e(0, 2), e(0, 0))};
  const RigidTransform rebuilt = cam_pos_transform(head, eye, angles.alt_rad, angles.az_rad);
  const double rotation_off = (rebuilt.rotation() - e).cwiseAbs().maxCoeff();
  const double position_off_mm = (rebuilt.translation() - cam_pos.translation()).norm();
  if (rotation_off > tolerance || position_off_mm > tolerance_mm) {
    std::ostringstream msg;
    msg << "not a CamPos of the " << eye_name(eye) << " eye: no (alt, az) produces it; the nearest, (alt "
        << rad_to_deg(angles.alt_rad) << ", az " << rad_to_deg(angles.az_rad) << ") deg, is off by " << position_off_mm
        << " mm in position and " << rotation_off << " in rotation";
    throw InvalidArgument(msg.str());
  }
  return angles;
}

std::ostream& operator<<(std::ostream& os, const HeadAngles& a) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(4) << "alt " << rad_to_deg(a.alt_rad) << "  az_left "
    << rad_to_deg(a.az_left_rad) << "  az_right " << rad_to_deg(a.az_right_rad) << " deg";
  return os << s.str();
}

std::ostream& operator<<(std::ostream& os, const HeadGeometry& h) {
  return os << "neck " << h.neck_offset_mm << "  left " << h.left_offset_mm << "  right " << h.right_offset_mm
            << "  alt_offset " << h.alt_offset_mm << "  az_offset " << h.az_offset_mm << " mm";
}

}  // namespace headkit
