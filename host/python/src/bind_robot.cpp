// SPDX-License-Identifier: MIT
// The report's section 15 state: Camera, HeadConfig and RobotConfig (the simulated PUMA
// and the head), frames as Poses that know their frames, angles in radians.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <sstream>

#include "headkit/headkit.hpp"
#include "named_pose.hpp"
#include "vision_batches.hpp"

namespace headkit::python {
namespace {

template <class T>
std::string printed(const T& value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

void bind_camera_and_head(py::module_& m) {
  py::class_<Camera>(m, "Camera", "A camera's intrinsic state (the report's Camera)")
      .def(py::init<>())
      .def_readwrite("intrinsics", &Camera::intrinsics)
      .def_readwrite("focus_distance_mm", &Camera::focus_distance_mm)
      .def_readwrite("f_stop", &Camera::f_stop, "0: not known")
      .def("lens", &Camera::lens, "the report's C matrix (Ca_Lens), 4 x 4")
      .def("phys_to_pixel", &Camera::phys_to_pixel, "the image centre (cx, cy), px")
      .def("__repr__", &printed<Camera>);

  py::class_<HeadConfig>(
      m, "HeadConfig",
      "The head's geometry, cameras and angles (the report's Head_Config), both eyes' CamAxis, CamPos "
      "and CamPos^-1 cached")
      .def(py::init<const HeadGeometry&, const Camera&, const Camera&>(), py::arg("geometry") = HeadGeometry(),
           py::arg("left") = Camera(), py::arg("right") = Camera())
      .def(
          "move",
          [](HeadConfig& h, double alt, double az_l, double az_r) {
            h.move({alt, az_l, az_r});
          },
          py::arg("alt_rad"), py::arg("az_left_rad"), py::arg("az_right_rad"), "Head_Move, radians")
      // Copies: changing one must not change the cached frames behind the head's back.
      .def_property_readonly("geometry", [](const HeadConfig& h) { return HeadGeometry(h.geometry()); })
      .def_property_readonly(
          "angles", [](const HeadConfig& h) { return angles_tuple(h.angles()); }, "(alt, az_left, az_right), radians")
      .def(
          "camera", [](HeadConfig& h, const std::string& eye) -> Camera& { return h.camera(eye_of(eye)); },
          py::arg("eye"), py::return_value_policy::reference_internal, "the eye's Camera (changes stay)")
      .def(
          "cam_axis",
          [](const HeadConfig& h, const std::string& eye) {
            return eye_of(eye) == Eye::left ? named(h.cam_axis<Eye::left>()) : named(h.cam_axis<Eye::right>());
          },
          py::arg("eye"), "Pose(FLANGE <- CamAxisL/R)")
      .def(
          "cam_pos",
          [](const HeadConfig& h, const std::string& eye) {
            return eye_of(eye) == Eye::left ? named(h.cam_pos<Eye::left>()) : named(h.cam_pos<Eye::right>());
          },
          py::arg("eye"), "Pose(FLANGE <- CamPosL/R) at the current angles")
      .def(
          "cam_pos_inverse",
          [](const HeadConfig& h, const std::string& eye) {
            return eye_of(eye) == Eye::left ? named(h.cam_pos_inverse<Eye::left>())
                                            : named(h.cam_pos_inverse<Eye::right>());
          },
          py::arg("eye"), "Pose(CamPosL/R <- FLANGE)")
      .def("stereo_rig", &HeadConfig::stereo_rig, "both eyes at the current angles")
      .def("__repr__", &printed<HeadConfig>);
}

}  // namespace

void bind_robot(py::module_& m) {
  bind_camera_and_head(m);
  py::class_<RobotConfig>(m, "RobotConfig", "The PUMA and the head (simulated arm), frames cached as they move")
      .def(py::init([](const HeadConfig& head) {
             return RobotConfig(RobotMode::simulated, PumaParameters::puma760(), head);
           }),
           py::arg("head") = HeadConfig(), "at VAL's INIT location with TOOL = NULLTOOL, head angles 0")
      .def("move_to", &RobotConfig::move_to, py::arg("location"), "move TOOL to a ValLocation")
      .def(
          "move_joints",
          [](RobotConfig& r, const std::array<double, 6>& joints_rad) {
            JointAngles j;
            j.rad = joints_rad;
            r.move_joints(j);
          },
          py::arg("joints_rad"), "the six joint angles in radians (forward kinematics)")
      .def_property_readonly(
          "joints",
          [](const RobotConfig& r) -> py::object {
            if (!r.joints()) return py::none();
            return py::cast(r.joints()->rad);
          },
          "the six joint angles in radians after move_joints, else None")
      .def("set_tool", &RobotConfig::set_tool, py::arg("relative_tool"),
           "Rob_Set_Tool: TOOL becomes this location w.r.t. T6 (ValLocation.flange_tool() for TOOL = FLANGE, "
           "ValLocation.null_tool() for VAL's default); the arm stays, so the TOOL location changes")
      // Copies, as HeadConfig.geometry: move_to and set_tool are the ways to change them.
      .def_property_readonly(
          "location", [](const RobotConfig& r) { return ValLocation(r.location()); },
          "TOOL in LAB as a ValLocation (a copy)")
      .def_property_readonly(
          "tool_location", [](const RobotConfig& r) { return ValLocation(r.tool_location()); },
          "the tool in force, w.r.t. T6 (a copy)")
      .def_property_readonly("head", py::overload_cast<>(&RobotConfig::head),
                             py::return_value_policy::reference_internal)
      .def(
          "move_head",
          [](RobotConfig& r, double alt, double az_l, double az_r) {
            r.move_head({alt, az_l, az_r});
          },
          py::arg("alt_rad"), py::arg("az_left_rad"), py::arg("az_right_rad"), "head angles in radians")
      .def_property_readonly(
          "head_angles", [](const RobotConfig& r) { return angles_tuple(r.head().angles()); },
          "(alt, az_left, az_right), radians")
      .def(
          "tool_in_lab", [](const RobotConfig& r) { return named(r.tool_in_lab()); }, "Pose(LAB <- TOOL), T7")
      .def(
          "tool_in_t6", [](const RobotConfig& r) { return named(r.tool_in_t6()); }, "Pose(T6 <- TOOL), A7")
      .def(
          "t6_in_lab", [](const RobotConfig& r) { return named(r.t6_in_lab()); }, "Pose(LAB <- T6)")
      .def(
          "flange_in_tool", [](const RobotConfig& r) { return named(r.flange_in_tool()); }, "Pose(TOOL <- FLANGE), A8")
      .def(
          "flange_in_lab", [](const RobotConfig& r) { return named(r.flange_in_lab()); }, "Pose(LAB <- FLANGE), T8")
      .def(
          "lab_in_flange", [](const RobotConfig& r) { return named(r.lab_in_flange()); }, "Pose(FLANGE <- LAB)")
      .def(
          "camera_in_lab",
          [](const RobotConfig& r, const std::string& eye) {
            return eye_of(eye) == Eye::left ? named(r.camera_in_lab<Eye::left>())
                                            : named(r.camera_in_lab<Eye::right>());
          },
          py::arg("eye"), "CamPos of 'left' or 'right' in LAB: Pose(LAB <- CamPosL/R)")
      .def(
          "to_flange",
          [](const RobotConfig& r, const Array& points_lab) {
            const auto p = columns_of<3>(points_lab, "points_lab_mm");
            Array out = new_rows(p.cols(), 3);
            auto o = columns_of_mutable<3>(out);
            const RigidTransform& t = r.lab_in_flange().transform();
            o = (t.rotation() * p).colwise() + t.translation();
            return out;
          },
          py::arg("points_lab_mm"), "LAB points (N, 3) in FLANGE coordinates")
      .def(
          "fixate_lab",
          [](RobotConfig& r, const Array& point_lab) {
            const HeadAngles a = fixate(r.head().geometry(),
                                        r.lab_in_flange() * Point<Lab>(vector3(point_lab, "the point")));
            r.move_head(a);
            return angles_tuple(a);
          },
          py::arg("point_lab_mm"),
          "point both eyes at a LAB point (moves the simulated head); (alt, az_left, az_right) radians")
      .def(
          "project",
          [](const RobotConfig& r, const std::string& eye, const Array& points) {
            const Eye e = eye_of(eye);
            const RigidTransform cam = e == Eye::left ? r.camera_in_lab<Eye::left>().transform()
                                                      : r.camera_in_lab<Eye::right>().transform();
            return project_through(r.head().camera(e).intrinsics, cam.inverse(), points);
          },
          py::arg("eye"), py::arg("points_lab_mm"),
          "LAB points (N, 3) to pixels (N, 2) in one eye (its Camera's intrinsics) at the head's current angles")
      .def(
          "triangulate",
          [](const RobotConfig& r, const Array& l, const Array& rt, const std::string& method) {
            return triangulate_through(r.head().stereo_rig(), l, rt, method, &r.flange_in_lab().transform());
          },
          py::arg("left"), py::arg("right"), py::arg("method") = "optimal",
          "pixels (N, 2) in each eye to LAB points (N, 3) at the head's current angles")
      .def("__repr__", [](const RobotConfig& r) { return "RobotConfig(location " + printed(r.location()) + ")"; });
}

}  // namespace headkit::python
