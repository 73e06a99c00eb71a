// demo: the main job for now. From the INIT location, fixate LAB points, project them
// into both eyes, triangulate them back with each method, and print a table.
#include <cstdio>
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
    text << "headkit kinematics demo: simulated PUMA at INIT (" << robot.location() << ")\n"
         << "Each LAB point is fixated by both eyes, projected into each image and triangulated back.\n\n";
    char line[200];
    std::snprintf(line, sizeof line, "%-20s %-28s %-20s %-20s %-9s %11s %13s\n", "LAB target (mm)",
                  "alt / az_L / az_R (deg)", "left pixel", "right pixel", "stereo", "error (mm)", "depth sd (mm)");
    text << line;
    for (const Eigen::Vector3d& lab : kDemoTargets_mm) {
      const Point<Lab> target(lab);
      robot.move_head(fixate(robot.head().geometry(), robot.lab_in_flange() * target));
      const HeadAngles& a = robot.head().angles();
      const Pixel left = project(camera, robot.camera_in_lab<Eye::left>(), target);
      const Pixel right = project(camera, robot.camera_in_lab<Eye::right>(), target);
      const StereoRig rig = robot.head().stereo_rig();
      Json methods = Json::object();
      bool first = true;
      for (StereoMethod m : {StereoMethod::pseudoinverse, StereoMethod::midpoint, StereoMethod::optimal}) {
        const Triangulated<Lab> s = expressed_in(robot.flange_in_lab(), rig.triangulate(m, left, right));
        const double error_mm = (s.point - target).norm();
        // At INIT the gaze is along LAB Y, so that is the depth direction.
        const double depth_sd_mm = std::sqrt(s.covariance_mm2(1, 1));
        methods[stereo_method_name(m)] = {{"point", vector_json(Eigen::VectorXd(s.point.vector()))},
                                         {"error_mm", error_mm},
                                         {"depth_sd_mm", depth_sd_mm}};
        char target_text[40] = "", angles_text[40] = "", left_text[40] = "", right_text[40] = "";
        if (first) {
          std::snprintf(target_text, sizeof target_text, "(%.0f, %.0f, %.0f)", lab.x(), lab.y(), lab.z());
          std::snprintf(angles_text, sizeof angles_text, "%.3f / %.3f / %.3f", rad_to_deg(a.alt_rad),
                        rad_to_deg(a.az_left_rad), rad_to_deg(a.az_right_rad));
          std::snprintf(left_text, sizeof left_text, "(%.3f, %.3f)", left.x(), left.y());
          std::snprintf(right_text, sizeof right_text, "(%.3f, %.3f)", right.x(), right.y());
        }
        std::snprintf(line, sizeof line, "%-20s %-28s %-20s %-20s %-9s %11.1e %13.2f\n", target_text, angles_text,
                      left_text, right_text, stereo_method_name(m), error_mm, depth_sd_mm);
        text << line;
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
    text << "\nEvery target lands on the image centre (255, 255) in both eyes and comes back from each stereo\n"
            "method; depth sd is the first-order standard deviation for 1 px of noise on each pixel coordinate.\n";
    ctx.emit(Json{{"location", robot.location().to_degrees()}, {"targets", rows}}, text.str());
  });
}

}  // namespace headkit::cli
