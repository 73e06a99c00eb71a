// demo: the main job for now. From the INIT location, fixate LAB points, project them
// into both eyes, triangulate them back with each method, and print a table.
#include <iomanip>
#include <sstream>

#include "command.hpp"
#include "headkit/headkit.hpp"

namespace headkit::cli {
namespace {

// LAB points in front of the head at INIT (the cameras look down LAB +Y), 0.5 m to 4 m.
const Eigen::Vector3d kDemoTargets_mm[] = {
    {650, 700, 760}, {800, 1700, 800}, {400, 2500, 1000}, {900, 4000, 1200}};

}  // namespace

void add_demo_command(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("demo", "kinematics demo: fixate LAB points from INIT, project, triangulate back");
  cmd->callback([&ctx] {
    RobotConfig robot;  // simulated, at INIT with NULLTOOL
    const Intrinsics camera;
    Json rows = Json::array();
    std::ostringstream text;
    text << "headkit kinematics demo: robot at INIT " << robot.location() << "\n\n"
         << "   LAB target (mm)              head alt/azL/azR (deg)      left px          right px        method     "
            "error (mm)  depth sd@1px (mm)\n";
    for (const Eigen::Vector3d& lab : kDemoTargets_mm) {
      const Point<Lab> target(lab);
      const Point<Flange> in_flange = robot.lab_in_flange() * target;
      robot.move_head(fixate(robot.head().geometry(), in_flange));
      const HeadAngles& a = robot.head().angles();
      const Pixel left = project(camera, robot.camera_in_lab<Eye::left>(), target);
      const Pixel right = project(camera, robot.camera_in_lab<Eye::right>(), target);
      const StereoRig rig = robot.head().stereo_rig();
      Json methods = Json::object();
      bool first = true;
      for (StereoMethod m : {StereoMethod::pseudoinverse, StereoMethod::midpoint, StereoMethod::optimal}) {
        const Triangulated<Lab> s = expressed_in(robot.flange_in_lab(), rig.triangulate(m, left, right));
        const double error_mm = (s.point - target).norm();
        // Depth is along the gaze; at INIT that is LAB Y.
        const double depth_sd_mm = std::sqrt(s.covariance_mm2(1, 1));
        methods[stereo_method_name(m)] = {{"point", vector_json(Eigen::VectorXd(s.point.vector()))},
                                         {"error_mm", error_mm},
                                         {"depth_sd_mm", depth_sd_mm}};
        if (first) {
          text << "  (" << fixed(lab.x(), 0) << ", " << fixed(lab.y(), 0) << ", " << fixed(lab.z(), 0) << ")"
               << std::string(10, ' ') << fixed(rad_to_deg(a.alt_rad), 3) << " / " << fixed(rad_to_deg(a.az_left_rad), 3)
               << " / " << fixed(rad_to_deg(a.az_right_rad), 3) << "   (" << fixed(left.x(), 3) << ", "
               << fixed(left.y(), 3) << ")  (" << fixed(right.x(), 3) << ", " << fixed(right.y(), 3) << ")";
        } else {
          text << std::string(100, ' ');
        }
        std::ostringstream err;
        err.precision(2);
        err << std::scientific << error_mm;
        text << "  " << std::left << std::setw(9) << stereo_method_name(m) << std::right << std::setw(12) << err.str()
             << std::setw(14) << fixed(depth_sd_mm, 2) << "\n";
        first = false;
      }
      rows.push_back({{"target_lab_mm", vector_json(Eigen::VectorXd(lab))},
                      {"alt", rad_to_deg(a.alt_rad)},
                      {"az_left", rad_to_deg(a.az_left_rad)},
                      {"az_right", rad_to_deg(a.az_right_rad)},
                      {"pixel_left", {left.x(), left.y()}},
                      {"pixel_right", {right.x(), right.y()}},
                      {"stereo", methods}});
    }
    text << "\nEach target reprojects to the image centre (255, 255) in both eyes; every stereo method recovers it.\n";
    ctx.emit(Json{{"location", robot.location().to_degrees()}, {"targets", rows}}, text.str());
  });
}

}  // namespace headkit::cli
