// VAL locations, the robot (simulated PUMA and head), frames as 4 x 4 arrays, fixation.
#include <pybind11/stl.h>

#include <sstream>

#include "headkit/headkit.hpp"
#include "numpy_views.hpp"

namespace headkit::python {
namespace {

py::tuple angles_tuple(const HeadAngles& a) { return py::make_tuple(a.alt_rad, a.az_left_rad, a.az_right_rad); }

}  // namespace

void bind_kinematics(py::module_& m) {
  py::class_<ValLocation>(m, "ValLocation", "A VAL location: X, Y, Z (mm) and O, A, T (degrees, VAL's units)")
      .def(py::init([](double x, double y, double z, double o, double a, double t) {
             return ValLocation::from_degrees(x, y, z, o, a, t);
           }),
           py::arg("x"), py::arg("y"), py::arg("z"), py::arg("o"), py::arg("a"), py::arg("t"))
      .def_static("init", &init_location, "VAL's INIT location (650, 190.13, 975, 90, -90, 0)")
      .def("to_list", &ValLocation::to_degrees, "[X, Y, Z, O, A, T] in mm and degrees")
      .def("tool_in_lab", [](const ValLocation& l) { return matrix4(tool_in_lab(l).matrix()); },
           "TOOL in LAB as a 4 x 4 matrix")
      .def_static("of_matrix", [](const Array& a) {
             return location_of(Pose<Lab, Tool>::from_matrix(matrix4_of(a, "the TOOL matrix")));
           }, "the location of a TOOL-in-LAB matrix (checked to be rigid)")
      .def("__repr__", [](const ValLocation& l) {
        std::ostringstream s;
        s << "ValLocation(" << l << ")";
        return s.str();
      });

  m.def("fixate", [](const Array& point_flange_mm) {
          return angles_tuple(fixate(HeadGeometry(), Point<Flange>(vector3(point_flange_mm, "the point"))));
        }, py::arg("point_flange_mm"),
        "(alt, az_left, az_right) in radians that centre a FLANGE point in both eyes; raises Unreachable");
  m.def("fixate_batch", [](const Array& points) {
          const auto p = columns_of<3>(points, "points");
          Array out = new_rows(p.cols(), 3);
          auto o = columns_of_mutable<3>(out);
          const HeadGeometry g;
          for (Eigen::Index i = 0; i < p.cols(); ++i) {
            const HeadAngles a = fixate(g, Point<Flange>(p.col(i)));
            o.col(i) << a.alt_rad, a.az_left_rad, a.az_right_rad;
          }
          return out;
        }, py::arg("points_flange_mm"), "fixate() for an (N, 3) array of FLANGE points: (N, 3) angles in radians");

  py::class_<RobotConfig>(m, "RobotConfig", "The PUMA and the head (simulated arm), frames cached as they move")
      .def(py::init<>(), "at VAL's INIT location with TOOL = NULLTOOL, head angles 0")
      .def("move_to", &RobotConfig::move_to, py::arg("location"), "move TOOL to a ValLocation")
      .def("move_joints", [](RobotConfig& r, const std::array<double, 6>& deg) {
             r.move_joints(JointAngles::from_degrees(deg));
           }, py::arg("joints_deg"), "the six joint angles in degrees (forward kinematics)")
      .def_property_readonly("location", &RobotConfig::location)
      .def("move_head", [](RobotConfig& r, double alt, double az_l, double az_r) { r.move_head({alt, az_l, az_r}); },
           py::arg("alt"), py::arg("az_left"), py::arg("az_right"), "head angles in radians")
      .def_property_readonly("head_angles", [](const RobotConfig& r) { return angles_tuple(r.head().angles()); })
      .def("flange_in_lab", [](const RobotConfig& r) { return matrix4(r.flange_in_lab().matrix()); })
      .def("lab_in_flange", [](const RobotConfig& r) { return matrix4(r.lab_in_flange().matrix()); })
      .def("t6_in_lab", [](const RobotConfig& r) { return matrix4(r.t6_in_lab().matrix()); })
      .def("tool_in_lab", [](const RobotConfig& r) { return matrix4(r.tool_in_lab().matrix()); })
      .def("camera_in_lab", [](const RobotConfig& r, const std::string& eye) {
             return matrix4(eye_of(eye) == Eye::left ? r.camera_in_lab<Eye::left>().matrix()
                                                      : r.camera_in_lab<Eye::right>().matrix());
           }, py::arg("eye"), "CamPos of 'left' or 'right' in LAB (4 x 4)")
      .def("to_flange", [](const RobotConfig& r, const Array& points_lab) {
             const auto p = columns_of<3>(points_lab, "points_lab_mm");
             Array out = new_rows(p.cols(), 3);
             auto o = columns_of_mutable<3>(out);
             const RigidTransform& t = r.lab_in_flange().transform();
             o = (t.rotation() * p).colwise() + t.translation();
             return out;
           }, py::arg("points_lab_mm"), "LAB points (N, 3) in FLANGE coordinates")
      .def("fixate_lab", [](RobotConfig& r, const Array& point_lab) {
             const HeadAngles a = fixate(r.head().geometry(), r.lab_in_flange() * Point<Lab>(vector3(point_lab, "the point")));
             r.move_head(a);
             return angles_tuple(a);
           }, py::arg("point_lab_mm"), "point both eyes at a LAB point (moves the simulated head); the angles, rad")
      .def("__repr__", [](const RobotConfig& r) {
        std::ostringstream s;
        s << "RobotConfig(location " << r.location() << ")";
        return s.str();
      });
}

}  // namespace headkit::python
