#include "headkit/camera.hpp"

#include <cmath>
#include <sstream>

#include "headkit/angles.hpp"
#include "headkit/error.hpp"

namespace headkit {

void Intrinsics::validate() const {
  if (!(std::isfinite(focal_px) && focal_px > 0)) throw InvalidArgument("camera: focal length must be > 0 px");
  if (!(std::isfinite(aspect) && aspect > 0)) throw InvalidArgument("camera: aspect ratio must be > 0");
  if (!std::isfinite(centre_x_px) || !std::isfinite(centre_y_px)) {
    throw InvalidArgument("camera: the image centre is not finite");
  }
}

Eigen::Matrix4d Intrinsics::c_matrix() const {
  Eigen::Matrix4d c = Eigen::Matrix4d::Zero();
  c(0, 0) = focal_px;
  c(1, 1) = focal_px * aspect;
  c(2, 2) = focal_px;
  c(3, 2) = 1.0;
  return c;
}

bool Intrinsics::try_project(const Eigen::Vector3d& p, Pixel& pixel) const {
  if (!(p.z() > 0.0) || !p.allFinite()) return false;
  const double inv_z = 1.0 / p.z();
  pixel = {focal_px * p.x() * inv_z + centre_x_px, focal_px * aspect * p.y() * inv_z + centre_y_px};
  return true;
}

Pixel Intrinsics::project(const Eigen::Vector3d& p) const {
  Pixel pixel;
  if (try_project(p, pixel)) return pixel;
  if (!p.allFinite()) throw InvalidArgument("cannot project a point with a non-finite coordinate");
  std::ostringstream msg;
  msg << "point (" << p.x() << ", " << p.y() << ", " << p.z() << ") mm in the camera frame is "
      << (p.z() == 0.0 ? "on" : "behind") << " the lens plane (z <= 0): it has no pixel";
  throw BehindCamera(msg.str());
}

Eigen::Vector3d Intrinsics::ray_through(const Pixel& pixel) const {
  if (!pixel.allFinite()) throw InvalidArgument("pixel coordinates are not finite");
  return {(pixel.x() - centre_x_px) / focal_px, (pixel.y() - centre_y_px) / (focal_px * aspect), 1.0};
}

double Intrinsics::x_offset_px_of_angle(double angle_rad) const { return focal_px * std::tan(angle_rad); }
double Intrinsics::y_offset_px_of_angle(double angle_rad) const { return focal_px * aspect * std::tan(angle_rad); }
double Intrinsics::angle_of_x_offset(double x_offset_px) const { return std::atan(x_offset_px / focal_px); }
double Intrinsics::angle_of_y_offset(double y_offset_px) const {
  return std::atan(y_offset_px / (focal_px * aspect));
}
double Intrinsics::model_pixels_per_deg_x() const { return focal_px * deg_to_rad(1.0); }
double Intrinsics::model_pixels_per_deg_y() const { return focal_px * aspect * deg_to_rad(1.0); }

void project_batch(const Intrinsics& camera, const RigidTransform& world_to_camera,
                   const Eigen::Ref<const Eigen::Matrix3Xd>& points_mm, Eigen::Ref<Eigen::Matrix2Xd> pixels) {
  if (pixels.cols() != points_mm.cols()) {
    throw InvalidArgument("project_batch: " + std::to_string(points_mm.cols()) + " points but room for " +
                          std::to_string(pixels.cols()) + " pixels");
  }
  // Fold the intrinsics into the rows of the 3x4 camera matrix once, so each point costs
  // one 3x4 product and one division.
  const Eigen::Matrix3d& r = world_to_camera.rotation();
  const Eigen::Vector3d& t = world_to_camera.translation();
  const double fx = camera.focal_px, fy = camera.focal_px * camera.aspect;
  const Eigen::RowVector3d row_x = fx * r.row(0), row_y = fy * r.row(1), row_z = r.row(2);
  const double tx = fx * t.x(), ty = fy * t.y(), tz = t.z();
  const double cx = camera.centre_x_px, cy = camera.centre_y_px;
  const Eigen::Index n = points_mm.cols();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double px = points_mm(0, i), py = points_mm(1, i), pz = points_mm(2, i);
    const double z = row_z(0) * px + row_z(1) * py + row_z(2) * pz + tz;
    if (!(z > 0.0)) {
      throw BehindCamera("project_batch: point " + std::to_string(i) +
                         " is at or behind the lens plane (or not finite): it has no pixel");
    }
    const double inv_z = 1.0 / z;
    pixels(0, i) = (row_x(0) * px + row_x(1) * py + row_x(2) * pz + tx) * inv_z + cx;
    pixels(1, i) = (row_y(0) * px + row_y(1) * py + row_y(2) * pz + ty) * inv_z + cy;
  }
}

std::ostream& operator<<(std::ostream& os, const Intrinsics& c) {
  return os << "f " << c.focal_px << " px  s " << c.aspect << "  centre (" << c.centre_x_px << ", " << c.centre_y_px
            << ") px  measured " << c.measured_pixels_per_deg_x << " / " << c.measured_pixels_per_deg_y << " px/deg";
}

}  // namespace headkit
