// SPDX-License-Identifier: MIT
// VAL locations and fixation, in radians (O, A, T too: VAL's degrees only through
// from_degrees / to_degrees).
#include <pybind11/stl.h>

#include <sstream>

#include "headkit/headkit.hpp"
#include "named_pose.hpp"
#include "vision_batches.hpp"

namespace headkit::python {
py::tuple angles_tuple(const HeadAngles& a) { return py::make_tuple(a.alt_rad, a.az_left_rad, a.az_right_rad); }

void bind_kinematics(py::module_& m) {
  py::class_<ValLocation>(m, "ValLocation",
                          "A VAL location: X, Y, Z (mm) and O, A, T (radians; from_degrees and to_degrees for VAL's "
                          "own degrees)")
      .def(py::init([](double x, double y, double z, double o, double a, double t) {
             return ValLocation{x, y, z, o, a, t};
           }),
           py::arg("x_mm"), py::arg("y_mm"), py::arg("z_mm"), py::arg("o_rad"), py::arg("a_rad"), py::arg("t_rad"))
      .def_static("from_degrees",
                  py::overload_cast<double, double, double, double, double, double>(&ValLocation::from_degrees),
                  py::arg("x_mm"), py::arg("y_mm"), py::arg("z_mm"), py::arg("o_deg"), py::arg("a_deg"),
                  py::arg("t_deg"), "X, Y, Z mm and O, A, T in degrees, as VAL prints them")
      .def_readwrite("x_mm", &ValLocation::x_mm)
      .def_readwrite("y_mm", &ValLocation::y_mm)
      .def_readwrite("z_mm", &ValLocation::z_mm)
      .def_readwrite("o_rad", &ValLocation::o_rad)
      .def_readwrite("a_rad", &ValLocation::a_rad)
      .def_readwrite("t_rad", &ValLocation::t_rad)
      .def_static("init", &init_location, "VAL's INIT location (650, 190.13, 975 mm, 90, -90, 0 deg)")
      .def_static("null_tool", &null_tool_location, "NULLTOOL, the relative location (0, 0, 0, 90, -90, 0 deg)")
      .def_static(
          "flange_tool", &flange_tool_location,
          "FLANGE w.r.t. T6, the relative location (0, 0, 0, -180, 0, -90 deg): set_tool(it) makes TOOL = FLANGE")
      .def(
          "to_list",
          [](const ValLocation& l) { return std::vector<double>{l.x_mm, l.y_mm, l.z_mm, l.o_rad, l.a_rad, l.t_rad}; },
          "[X, Y, Z, O, A, T] in mm and radians")
      .def("to_degrees", &ValLocation::to_degrees, "[X, Y, Z, O, A, T] in mm and degrees (VAL's units)")
      .def(
          "tool_in_lab", [](const ValLocation& l) { return named(tool_in_lab(l)); },
          "as an absolute location: Pose(LAB <- TOOL)")
      .def(
          "tool_in_t6", [](const ValLocation& l) { return named(tool_transform(l)); },
          "as a relative location (a tool w.r.t. T6): Pose(T6 <- TOOL)")
      .def_static(
          "of_matrix", [](const py::object& p) { return location_of(typed_pose<Lab, Tool>(p, "the TOOL pose")); },
          py::arg("tool_in_lab"), "the absolute location of a Pose(LAB <- TOOL) or a 4 x 4 matrix (checked rigid)")
      .def_static(
          "of_tool_in_t6",
          [](const py::object& p) { return relative_location_of(typed_pose<T6, Tool>(p, "the tool pose")); },
          py::arg("tool_in_t6"), "the relative location of a Pose(T6 <- TOOL) or a 4 x 4 matrix")
      .def("__repr__", [](const ValLocation& l) {
        std::ostringstream s;
        s << "ValLocation(" << l << ")";
        return s.str();
      });

  m.def(
      "fixate",
      [](const Array& point_flange_mm, const HeadGeometry& g) {
        return angles_tuple(fixate(g, Point<Flange>(vector3(point_flange_mm, "the point"))));
      },
      py::arg("point_flange_mm"), py::arg("geometry") = HeadGeometry(),
      "(alt, az_left, az_right) in radians that centre a FLANGE point in both eyes; raises Unreachable");
  m.def(
      "fixate_batch",
      [](const Array& points, const HeadGeometry& g) {
        const auto p = columns_of<3>(points, "points");
        Array out = new_rows(p.cols(), 3);
        auto o = columns_of_mutable<3>(out);
        for (Eigen::Index i = 0; i < p.cols(); ++i) {
          const HeadAngles a = fixate(g, Point<Flange>(p.col(i)));
          o.col(i) << a.alt_rad, a.az_left_rad, a.az_right_rad;
        }
        return out;
      },
      py::arg("points_flange_mm"), py::arg("geometry") = HeadGeometry(),
      "fixate() for an (N, 3) array of FLANGE points: (N, 3) angles in radians");
}

}  // namespace headkit::python
