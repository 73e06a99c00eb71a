#include "headkit/stereo.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "headkit/error.hpp"

namespace headkit {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Matrix3d inverse_intrinsic_matrix(const Intrinsics& c) {
  const double fy = c.focal_px * c.aspect;
  Eigen::Matrix3d k_inv;
  k_inv << 1.0 / c.focal_px, 0, -c.centre_x_px / c.focal_px, 0, 1.0 / fy, -c.centre_y_px / fy, 0, 0, 1;
  return k_inv;
}

// Closest point between the rays c_l + a_l u_l and c_r + a_r u_r: the midpoint of the
// common perpendicular (report section 12). Needs u_l x u_r != 0 (checked by the caller).
Eigen::Vector3d ray_midpoint(const Eigen::Vector3d& c_l, const Eigen::Vector3d& u_l, const Eigen::Vector3d& c_r,
                             const Eigen::Vector3d& u_r) {
  const Eigen::Vector3d delta = c_r - c_l;
  const double b = u_l.dot(u_r), d_l = u_l.dot(delta), d_r = u_r.dot(delta);
  const double inv_den = 1.0 / (1.0 - b * b);
  const double a_l = (d_l - b * d_r) * inv_den;
  const double a_r = (b * d_l - d_r) * inv_den;
  return 0.5 * ((c_l + a_l * u_l) + (c_r + a_r * u_r));
}

// Section 11's two rows for one eye: (x~ T2 - f T0) . p = f T03 - x~ T23 and the same with
// f s, T1 and y~, where T maps FLANGE to the camera.
void pseudoinverse_rows(const Intrinsics& cam, const RigidTransform& flange_to_cam, const Pixel& pixel,
                        Eigen::Matrix<double, 4, 3>& a, Eigen::Vector4d& b, int row) {
  const Eigen::Matrix3d& r = flange_to_cam.rotation();
  const Eigen::Vector3d& t = flange_to_cam.translation();
  const Eigen::Vector2d c = cam.centred(pixel);
  const double fx = cam.focal_px, fy = cam.focal_px * cam.aspect;
  a.row(row) = c.x() * r.row(2) - fx * r.row(0);
  b(row) = fx * t.x() - c.x() * t.z();
  a.row(row + 1) = c.y() * r.row(2) - fy * r.row(1);
  b(row + 1) = fy * t.y() - c.y() * t.z();
}

// Lindstrom's niter2: the smallest (in the L2 sense) pixel corrections that put the two
// pixels exactly on one epipolar pair, x^T F x' = 0, in two iterations.
void lindstrom_correct(const Eigen::Matrix3d& f, Pixel& left, Pixel& right) {
  const Eigen::Vector3d x(left.x(), left.y(), 1.0), xp(right.x(), right.y(), 1.0);
  const Eigen::Matrix2d e = f.topLeftCorner<2, 2>();
  Eigen::Vector2d n = (f * xp).head<2>();
  Eigen::Vector2d np = (f.transpose() * x).head<2>();
  const double a = n.dot(e * np);
  const double b = 0.5 * (n.squaredNorm() + np.squaredNorm());
  const double c = x.dot(f * xp);
  const double d = std::sqrt(b * b - a * c);
  double lambda = c / (b + d);
  Eigen::Vector2d dx = lambda * n, dxp = lambda * np;
  n -= e * dxp;
  np -= e.transpose() * dx;
  lambda *= 2.0 * d / (n.squaredNorm() + np.squaredNorm());
  left -= lambda * n;
  right -= lambda * np;
}

}  // namespace

const char* stereo_method_name(StereoMethod m) {
  switch (m) {
    case StereoMethod::pseudoinverse: return "pinv";
    case StereoMethod::midpoint: return "midpoint";
    case StereoMethod::optimal: return "optimal";
  }
  return "?";
}

StereoMethod parse_stereo_method(const std::string& name) {
  if (name == "pinv" || name == "pseudoinverse") return StereoMethod::pseudoinverse;
  if (name == "midpoint") return StereoMethod::midpoint;
  if (name == "optimal") return StereoMethod::optimal;
  throw InvalidArgument("unknown stereo method '" + name + "' (expected pinv, midpoint or optimal)");
}

const char* stereo_status_name(StereoStatus s) {
  switch (s) {
    case StereoStatus::ok: return "ok";
    case StereoStatus::nearly_parallel: return "nearly parallel rays";
    case StereoStatus::behind_camera: return "rays meet behind a camera";
    case StereoStatus::invalid_input: return "non-finite pixel";
  }
  return "?";
}

StereoRig::StereoRig(const HeadGeometry& head, const HeadAngles& angles, const Intrinsics& left,
                     const Intrinsics& right)
    : left_camera_(left),
      right_camera_(right),
      left_pose_(cam_pos<Eye::left>(head, angles)),
      right_pose_(cam_pos<Eye::right>(head, angles)),
      flange_to_left_(left_pose_.transform().inverse()),
      flange_to_right_(right_pose_.transform().inverse()) {
  head.validate();
  left.validate();
  right.validate();
  // X_L = R X_R + t with (R, t) the right camera in the left one; E = [t]x R.
  const RigidTransform right_in_left = flange_to_left_ * right_pose_.transform();
  const Eigen::Matrix3d essential = skew(right_in_left.translation()) * right_in_left.rotation();
  const Eigen::Matrix3d f = inverse_intrinsic_matrix(left).transpose() * essential * inverse_intrinsic_matrix(right);
  fundamental_ = f / f.norm();  // scale is free; unit norm keeps niter2's arithmetic tame
}

StereoStatus StereoRig::solve(StereoMethod method, const Pixel& left_px, const Pixel& right_px,
                              double min_parallax_rad, Eigen::Vector3d& point) const {
  if (!left_px.allFinite() || !right_px.allFinite()) return StereoStatus::invalid_input;
  Pixel left = left_px, right = right_px;
  if (method == StereoMethod::optimal) lindstrom_correct(fundamental_, left, right);

  const Eigen::Vector3d u_l = (left_pose_.rotation() * left_camera_.ray_through(left)).normalized();
  const Eigen::Vector3d u_r = (right_pose_.rotation() * right_camera_.ray_through(right)).normalized();
  if (u_l.cross(u_r).norm() < min_parallax_rad) return StereoStatus::nearly_parallel;

  if (method == StereoMethod::pseudoinverse) {
    Eigen::Matrix<double, 4, 3> a;
    Eigen::Vector4d b;
    pseudoinverse_rows(left_camera_, flange_to_left_, left, a, b, 0);
    pseudoinverse_rows(right_camera_, flange_to_right_, right, a, b, 2);
    const Eigen::Matrix3d normal = a.transpose() * a;
    point = normal.inverse() * (a.transpose() * b);
  } else {
    point = ray_midpoint(left_pose_.translation(), u_l, right_pose_.translation(), u_r);
  }
  if (!((flange_to_left_.apply(point)).z() > 0.0) || !((flange_to_right_.apply(point)).z() > 0.0)) {
    return StereoStatus::behind_camera;
  }
  return StereoStatus::ok;
}

StereoPoint StereoRig::triangulate(StereoMethod method, const Pixel& left, const Pixel& right,
                                   const StereoOptions& options) const {
  StereoPoint out;
  Eigen::Vector3d p;
  out.status = solve(method, left, right, options.min_parallax_rad, p);
  if (!out.ok()) {
    out.point = Point<Flange>(Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
    out.ray_gap_mm = out.reprojection_rms_px = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  out.point = Point<Flange>(p);

  const Eigen::Vector3d u_l = left_pose_.rotation() * left_camera_.ray_through(left);
  const Eigen::Vector3d u_r = right_pose_.rotation() * right_camera_.ray_through(right);
  const Eigen::Vector3d normal = u_l.cross(u_r).normalized();
  out.ray_gap_mm = std::abs((right_pose_.translation() - left_pose_.translation()).dot(normal));

  const Pixel back_l = left_camera_.project(flange_to_left_.apply(p));
  const Pixel back_r = right_camera_.project(flange_to_right_.apply(p));
  out.reprojection_rms_px = std::sqrt(0.5 * ((back_l - left).squaredNorm() + (back_r - right).squaredNorm()));

  if (options.covariance) {
    // First order: Sigma = sigma^2 J J^T with J = d point / d (x_L, y_L, x_R, y_R),
    // taken by central differences of this same method, so each method gets its own.
    constexpr double kStep_px = 1e-3;
    Eigen::Matrix<double, 3, 4> jacobian;
    bool all_ok = true;
    for (int k = 0; k < 4; ++k) {
      Pixel lp = left, lm = left, rp = right, rm = right;
      if (k < 2) {
        lp(k) += kStep_px;
        lm(k) -= kStep_px;
      } else {
        rp(k - 2) += kStep_px;
        rm(k - 2) -= kStep_px;
      }
      Eigen::Vector3d plus, minus;
      all_ok &= solve(method, lp, rp, options.min_parallax_rad, plus) == StereoStatus::ok;
      all_ok &= solve(method, lm, rm, options.min_parallax_rad, minus) == StereoStatus::ok;
      jacobian.col(k) = (plus - minus) / (2.0 * kStep_px);
    }
    out.covariance_mm2 = all_ok ? Eigen::Matrix3d(options.pixel_sigma_px * options.pixel_sigma_px * jacobian *
                                                  jacobian.transpose())
                                : Eigen::Matrix3d::Constant(std::numeric_limits<double>::infinity());
  }
  return out;
}

Eigen::Index StereoRig::triangulate_batch(StereoMethod method, const Eigen::Ref<const Eigen::Matrix2Xd>& left,
                                          const Eigen::Ref<const Eigen::Matrix2Xd>& right,
                                          Eigen::Ref<Eigen::Matrix3Xd> points, StereoStatus* status,
                                          double min_parallax_rad) const {
  if (left.cols() != right.cols() || points.cols() != left.cols()) {
    throw InvalidArgument("triangulate_batch: " + std::to_string(left.cols()) + " left pixels, " +
                          std::to_string(right.cols()) + " right pixels and room for " +
                          std::to_string(points.cols()) + " points must all be equal");
  }
  Eigen::Index failures = 0;
  for (Eigen::Index i = 0; i < left.cols(); ++i) {
    Eigen::Vector3d p;
    const StereoStatus s = solve(method, left.col(i), right.col(i), min_parallax_rad, p);
    if (s != StereoStatus::ok) {
      p.setConstant(std::numeric_limits<double>::quiet_NaN());
      ++failures;
    }
    points.col(i) = p;
    if (status != nullptr) status[i] = s;
  }
  return failures;
}

std::ostream& operator<<(std::ostream& os, const StereoPoint& s) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(4) << s.point << "  gap " << s.ray_gap_mm << " mm  reprojection "
      << s.reprojection_rms_px << " px  sd (" << std::sqrt(s.covariance_mm2(0, 0)) << ", "
      << std::sqrt(s.covariance_mm2(1, 1)) << ", " << std::sqrt(s.covariance_mm2(2, 2)) << ") mm  ["
      << stereo_status_name(s.status) << "]";
  return os << out.str();
}

}  // namespace headkit
