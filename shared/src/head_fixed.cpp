// SPDX-License-Identifier: MIT
#include "headkit/shared/head_fixed.hpp"

namespace headkit::fx {
namespace {

// Sum of three Q30 x Q16 products, rounded once, to Q16.
Millimetres dot_q30_mm(Q30 a, Millimetres x, Q30 b, Millimetres y, Q30 c, Millimetres z) {
  const int64_t sum = int64_t{a.raw} * x.raw + int64_t{b.raw} * y.raw + int64_t{c.raw} * z.raw;
  return Millimetres::from_raw(saturate_to_int32(shift_round(sum, 30)));
}

// Sum of three Q30 x Q30 products, rounded once, to Q30.
Q30 dot_q30(Q30 a, Q30 x, Q30 b, Q30 y, Q30 c, Q30 z) {
  const int64_t sum = int64_t{a.raw} * x.raw + int64_t{b.raw} * y.raw + int64_t{c.raw} * z.raw;
  return Q30::from_raw(saturate_to_int32(shift_round(sum, 30)));
}

// f * numerator / denominator in Q16 pixels, rounded and saturated; denominator > 0.
Pixels scaled_quotient(Pixels f, int32_t numerator, int32_t denominator) {
  return Pixels::from_raw(saturate_to_int32(divide_round(int64_t{f.raw} * numerator, denominator)));
}

Pixels focal_y(const Camera& camera) { return multiply<Pixels>(camera.focal, camera.aspect); }

}  // namespace

CamPose cam_pose(const HeadGeometry& head, Eye eye, Angle alt, Angle az) {
  const SinCos a = sincos(alt), z = sincos(az);
  CamPose pose;
  // Rx(alt) Ry(az) multiplied out.
  pose.rotation.m[0][0] = z.cos;
  pose.rotation.m[0][1] = Q30::from_raw(0);
  pose.rotation.m[0][2] = z.sin;
  pose.rotation.m[1][0] = multiply<Q30>(a.sin, z.sin);
  pose.rotation.m[1][1] = a.cos;
  pose.rotation.m[1][2] = -multiply<Q30>(a.sin, z.cos);
  pose.rotation.m[2][0] = -multiply<Q30>(a.cos, z.sin);
  pose.rotation.m[2][1] = a.sin;
  pose.rotation.m[2][2] = multiply<Q30>(a.cos, z.cos);
  // CamAxis + Rx(alt) (AZ sin az, ALT, AZ cos az).
  const Millimetres lx = scale(head.az_offset, z.sin), lz = scale(head.az_offset, z.cos);
  pose.centre.x = head.eye_offset(eye) + lx;
  pose.centre.y = head.neck_offset + scale(head.alt_offset, a.cos) - scale(lz, a.sin);
  pose.centre.z = scale(head.alt_offset, a.sin) + scale(lz, a.cos);
  return pose;
}

namespace {

// The altitude that puts a FLANGE point in the plane of both optic axes: relative to the
// tilt axis, alt = atan2(-q_y, q_z) - asin(d / h). The same for both eyes.
Status altitude_for(const HeadGeometry& head, const Vec3mm& target, Angle& alt) {
  const Millimetres qy = target.y - head.neck_offset;
  const Millimetres qz = target.z;
  const Millimetres d = -head.alt_offset;
  const Millimetres h = hypot(qy, qz);
  if (h <= d) return Status::inside_altitude_circle;
  alt = atan2((-qy).raw, qz.raw) - asin(ratio(d, h));
  return Status::ok;
}

// One eye's azimuth once the altitude is known: atan2(q_x, q_z cos(alt) - q_y sin(alt)).
Status azimuth_for(const HeadGeometry& head, Eye eye, const Vec3mm& target, const SinCos& alt, Angle& az) {
  const Millimetres qx = target.x - head.eye_offset(eye);
  const Millimetres qy = target.y - head.neck_offset;
  const Millimetres forward = scale(target.z, alt.cos) - scale(qy, alt.sin);
  // Beyond the lens along the optic axis: |(q_x, forward)| > AZ_OFFSET, compared squared.
  const int64_t reach2 = int64_t{qx.raw} * qx.raw + int64_t{forward.raw} * forward.raw;
  if (reach2 <= int64_t{head.az_offset.raw} * head.az_offset.raw) return Status::too_close;
  az = atan2(qx.raw, forward.raw);
  return Status::ok;
}

}  // namespace

Status aim_eye(const HeadGeometry& head, Eye eye, const Vec3mm& target, Angle& alt_out, Angle& az_out) {
  Angle alt, az;
  Status s = altitude_for(head, target, alt);
  if (s == Status::ok) s = azimuth_for(head, eye, target, sincos(alt), az);
  if (s != Status::ok) return s;
  if (!alt.within(head.max_alt) || !az.within(head.max_az)) return Status::out_of_range;
  alt_out = alt;
  az_out = az;
  return Status::ok;
}

Status fixate(const HeadGeometry& head, const Vec3mm& target, HeadAngles& angles) {
  // One altitude (the tilt axis is shared), then each eye's azimuth.
  Angle alt, az_left, az_right;
  Status s = altitude_for(head, target, alt);
  const SinCos a = sincos(alt);
  if (s == Status::ok) s = azimuth_for(head, Eye::left, target, a, az_left);
  if (s == Status::ok) s = azimuth_for(head, Eye::right, target, a, az_right);
  if (s != Status::ok) return s;
  if (!alt.within(head.max_alt) || !az_left.within(head.max_az) || !az_right.within(head.max_az)) {
    return Status::out_of_range;
  }
  angles = {alt, az_left, az_right};
  return Status::ok;
}

Status project(const HeadGeometry& head, const Camera& camera, Eye eye, Angle alt, Angle az, const Vec3mm& point,
               Pixel& pixel) {
  const CamPose pose = cam_pose(head, eye, alt, az);
  const Rotation& r = pose.rotation;
  const Millimetres vx = point.x - pose.centre.x, vy = point.y - pose.centre.y, vz = point.z - pose.centre.z;
  // R^T v: the point in the camera frame.
  const Millimetres x = dot_q30_mm(r.m[0][0], vx, r.m[1][0], vy, r.m[2][0], vz);
  const Millimetres y = dot_q30_mm(r.m[0][1], vx, r.m[1][1], vy, r.m[2][1], vz);
  const Millimetres z = dot_q30_mm(r.m[0][2], vx, r.m[1][2], vy, r.m[2][2], vz);
  if (z.raw <= 0) return Status::behind_camera;
  pixel.x = camera.centre_x + scaled_quotient(camera.focal, x.raw, z.raw);
  pixel.y = camera.centre_y + scaled_quotient(focal_y(camera), y.raw, z.raw);
  return Status::ok;
}

Pixels x_offset_of_angle(const Camera& camera, Angle a) {
  const SinCos sc = sincos(a);
  if (sc.cos.raw <= 0) return Pixels::from_raw(sc.sin.raw >= 0 ? kInt32Max : kInt32Min);
  return scaled_quotient(camera.focal, sc.sin.raw, sc.cos.raw);
}

Pixels y_offset_of_angle(const Camera& camera, Angle a) {
  const SinCos sc = sincos(a);
  if (sc.cos.raw <= 0) return Pixels::from_raw(sc.sin.raw >= 0 ? kInt32Max : kInt32Min);
  return scaled_quotient(focal_y(camera), sc.sin.raw, sc.cos.raw);
}

Angle angle_of_x_offset(const Camera& camera, Pixels offset) { return atan2(offset.raw, camera.focal.raw); }
Angle angle_of_y_offset(const Camera& camera, Pixels offset) { return atan2(offset.raw, focal_y(camera).raw); }

void centre_pixel(const Camera& camera, Angle alt, Angle az, const Pixel& pixel, Angle& new_alt, Angle& new_az) {
  // The ray (x~/f, y~/(f s), 1) in the camera, turned into FLANGE by Rx(alt) Ry(az).
  const Q30 rx = ratio(pixel.x - camera.centre_x, camera.focal);
  const Q30 ry = ratio(pixel.y - camera.centre_y, focal_y(camera));
  const Q30 one = Q30::one();
  const SinCos a = sincos(alt), z = sincos(az);
  const Q30 sa_sz = multiply<Q30>(a.sin, z.sin), sa_cz = multiply<Q30>(a.sin, z.cos);
  const Q30 ca_sz = multiply<Q30>(a.cos, z.sin), ca_cz = multiply<Q30>(a.cos, z.cos);
  const Q30 dx = dot_q30(z.cos, rx, Q30::from_raw(0), ry, z.sin, one);
  const Q30 dy = dot_q30(sa_sz, rx, a.cos, ry, -sa_cz, one);
  const Q30 dz = dot_q30(-ca_sz, rx, a.sin, ry, ca_cz, one);
  // The gaze along d: alt = atan2(-d_y, d_z), az = atan2(d_x, |(d_y, d_z)|).
  new_alt = atan2((-dy).raw, dz.raw);
  new_az = atan2(dx.raw, hypot(dy, dz).raw);
}

void centring_step_small_angle(const Camera& camera, const Pixel& pixel, Angle& d_alt, Angle& d_az) {
  const int64_t ox = (pixel.x - camera.centre_x).raw, oy = (pixel.y - camera.centre_y).raw;
  // Right of centre turns right (+az); below centre looks down (-alt).
  d_az = Angle{static_cast<uint32_t>(shift_round(ox * camera.measured_steps_per_raw_px_x_q24, 24))};
  d_alt = Angle{static_cast<uint32_t>(-shift_round(oy * camera.measured_steps_per_raw_px_y_q24, 24))};
}

}  // namespace headkit::fx
