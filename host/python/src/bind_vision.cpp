// The camera, projection and stereo over NumPy batches, and the gaze Jacobians.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "headkit/headkit.hpp"
#include "numpy_views.hpp"

namespace headkit::python {
namespace {

Array project_through(const Intrinsics& camera, const RigidTransform& world_to_camera, const Array& points) {
  const auto p = columns_of<3>(points, "points");
  Array out = new_rows(p.cols(), 2);
  project_batch(camera, world_to_camera, p, columns_of_mutable<2>(out));  // BehindCamera names the point
  return out;
}

Array triangulate_through(const StereoRig& rig, const Array& left, const Array& right, const std::string& method,
                          const RigidTransform* to_frame) {
  const auto l = columns_of<2>(left, "left pixels");
  const auto r = columns_of<2>(right, "right pixels");
  if (l.cols() != r.cols()) {
    throw InvalidArgument("left and right pixels differ in count (" + std::to_string(l.cols()) + " and " +
                          std::to_string(r.cols()) + ")");
  }
  Array out = new_rows(l.cols(), 3);
  auto o = columns_of_mutable<3>(out);
  rig.triangulate_batch(parse_stereo_method(method), l, r, o);  // points that fail are NaN
  if (to_frame) o = (to_frame->rotation() * o).colwise() + to_frame->translation();
  return out;
}

}  // namespace

void bind_vision(py::module_& m) {
  py::class_<Intrinsics>(m, "Intrinsics", "The pinhole camera (report section 4), the report's constants by default")
      .def(py::init<>())
      .def_readwrite("focal_px", &Intrinsics::focal_px)
      .def_readwrite("aspect", &Intrinsics::aspect)
      .def_readwrite("centre_x_px", &Intrinsics::centre_x_px)
      .def_readwrite("centre_y_px", &Intrinsics::centre_y_px)
      .def("project", [](const Intrinsics& c, const Array& points) {
             c.validate();
             return project_through(c, RigidTransform::identity(), points);
           }, py::arg("points_camera_mm"), "camera-frame points (N, 3) to pixels (N, 2)");

  m.def("project", [](const std::string& eye, double alt, double az, const Array& points, const Intrinsics& camera) {
          const RigidTransform cam = cam_pos_transform(HeadGeometry(), eye_of(eye), alt, az);
          return project_through(camera, cam.inverse(), points);
        }, py::arg("eye"), py::arg("alt"), py::arg("az"), py::arg("points_flange_mm"), py::arg("camera") = Intrinsics(),
        "FLANGE points (N, 3) to pixels (N, 2) in one eye at (alt, az) radians; raises BehindCamera");

  py::enum_<StereoStatus>(m, "StereoStatus")
      .value("ok", StereoStatus::ok)
      .value("nearly_parallel", StereoStatus::nearly_parallel)
      .value("behind_camera", StereoStatus::behind_camera)
      .value("invalid_input", StereoStatus::invalid_input);

  py::class_<StereoRig>(m, "StereoRig", "Both eyes at given angles: triangulation in FLANGE")
      .def(py::init([](double alt, double az_l, double az_r, const Intrinsics& l, const Intrinsics& r) {
             return StereoRig(HeadGeometry(), {alt, az_l, az_r}, l, r);
           }),
           py::arg("alt"), py::arg("az_left"), py::arg("az_right"), py::arg("left") = Intrinsics(),
           py::arg("right") = Intrinsics())
      .def("triangulate", [](const StereoRig& rig, const Array& l, const Array& r, const std::string& method) {
             return triangulate_through(rig, l, r, method, nullptr);
           }, py::arg("left"), py::arg("right"), py::arg("method") = "optimal",
           "pixels (N, 2) in each eye to FLANGE points (N, 3); NaN rows where a point cannot be placed")
      .def("triangulate_point", [](const StereoRig& rig, const Array& l, const Array& r, const std::string& method,
                                   double sigma_px) {
             StereoOptions o;
             o.pixel_sigma_px = sigma_px;
             const auto lp = columns_of<2>(l, "left pixel"), rp = columns_of<2>(r, "right pixel");
             if (lp.cols() != 1 || rp.cols() != 1) throw InvalidArgument("triangulate_point takes one pixel per eye");
             const StereoPoint s = rig.triangulate(parse_stereo_method(method), lp.col(0), rp.col(0), o);
             py::dict d;
             d["point"] = Eigen::Vector3d(s.point.vector());
             d["covariance_mm2"] = s.covariance_mm2;
             d["ray_gap_mm"] = s.ray_gap_mm;
             d["reprojection_rms_px"] = s.reprojection_rms_px;
             d["status"] = s.status;
             return d;
           }, py::arg("left"), py::arg("right"), py::arg("method") = "optimal", py::arg("pixel_sigma_px") = 1.0,
           "one point with its residuals and first-order covariance (FLANGE, mm)");

  auto robot = py::reinterpret_borrow<py::class_<RobotConfig>>(m.attr("RobotConfig"));
  robot
      .def("project", [](const RobotConfig& r, const std::string& eye, const Array& points, const Intrinsics& camera) {
             const RigidTransform cam = eye_of(eye) == Eye::left ? r.camera_in_lab<Eye::left>().transform()
                                                                 : r.camera_in_lab<Eye::right>().transform();
             return project_through(camera, cam.inverse(), points);
           }, py::arg("eye"), py::arg("points_lab_mm"), py::arg("camera") = Intrinsics(),
           "LAB points (N, 3) to pixels (N, 2) in one eye at the head's current angles")
      .def("triangulate", [](const RobotConfig& r, const Array& l, const Array& rt, const std::string& method) {
             return triangulate_through(r.head().stereo_rig(), l, rt, method, &r.flange_in_lab().transform());
           }, py::arg("left"), py::arg("right"), py::arg("method") = "optimal",
           "pixels (N, 2) in each eye to LAB points (N, 3) at the head's current angles");

  m.def("fixation_jacobian", [](const Array& p) {
          return fixation_jacobian(HeadGeometry(), Point<Flange>(vector3(p, "the point")));
        }, py::arg("point_flange_mm"), "d(alt, az_left, az_right)/d(point in FLANGE): 3 x 3, rad per mm");
  m.def("gaze_jacobian", [](const Array& flange_in_lab, const Array& target_lab) {
          return gaze_jacobian(HeadGeometry(), Pose<Lab, Flange>::from_matrix(matrix4_of(flange_in_lab, "flange_in_lab")),
                               Point<Lab>(vector3(target_lab, "the target")));
        }, py::arg("flange_in_lab"), py::arg("target_lab_mm"),
        "head rates = G [v; w] that hold a LAB point while FLANGE moves with twist (v mm/s, w rad/s in LAB): 3 x 6");
}

}  // namespace headkit::python
