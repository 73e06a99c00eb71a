// SPDX-License-Identifier: MIT
// demo: the kinematics alone (no head). From the INIT location, fixate LAB points, project
// them into both eyes, triangulate them back with each method, and print a table.
#include <sstream>
#include <vector>

#include "commands/commands.hpp"
#include "headkit/headkit.hpp"

namespace headkit::cli {
namespace {

// LAB points in front of the head at INIT (the cameras look down LAB +Y), 0.5 m to 4 m.
const Eigen::Vector3d kDemoTargets_mm[] = {{650, 700, 760}, {800, 1700, 800}, {400, 2500, 1000}, {900, 4000, 1200}};

constexpr StereoMethod kMethods[] = {StereoMethod::pseudoinverse, StereoMethod::midpoint, StereoMethod::optimal};

struct DemoRow {
  Eigen::Vector3d target_lab_mm;
  HeadAngles angles;
  Pixel left, right;
  std::vector<Triangulated<Lab>> stereo;  // one per kMethods
};

struct DemoResult {
  ValLocation location;
  std::vector<DemoRow> rows;
};

// At INIT the gaze is along LAB Y, so that is the depth direction.
double depth_sd_mm(const Triangulated<Lab>& s) { return std::sqrt(s.covariance_mm2(1, 1)); }

DemoResult run() {
  RobotConfig robot;  // simulated, at INIT with NULLTOOL
  const Intrinsics camera;
  DemoResult r{robot.location(), {}};
  for (const Eigen::Vector3d& lab : kDemoTargets_mm) {
    const Point<Lab> target(lab);
    robot.move_head(fixate(robot.head().geometry(), robot.lab_in_flange() * target));
    DemoRow row{lab,
                robot.head().angles(),
                project(camera, robot.camera_in_lab<Eye::left>(), target),
                project(camera, robot.camera_in_lab<Eye::right>(), target),
                {}};
    const StereoRig rig = robot.head().stereo_rig();
    for (StereoMethod m : kMethods)
      row.stereo.push_back(expressed_in(robot.flange_in_lab(), rig.triangulate(m, row.left, row.right)));
    r.rows.push_back(row);
  }
  return r;
}

Json to_json(const DemoResult& r) {
  Json rows = Json::array();
  for (const DemoRow& row : r.rows) {
    Json methods = Json::object();
    for (std::size_t i = 0; i < row.stereo.size(); ++i) {
      const Triangulated<Lab>& s = row.stereo[i];
      methods[stereo_method_name(kMethods[i])] = {{"point", vector_json(Eigen::VectorXd(s.point.vector()))},
                                                  {"error_mm", (s.point.vector() - row.target_lab_mm).norm()},
                                                  {"depth_sd_mm", depth_sd_mm(s)}};
    }
    rows.push_back({{"target_lab_mm", vector_json(Eigen::VectorXd(row.target_lab_mm))},
                    {"alt", rad_to_deg(row.angles.alt_rad)},
                    {"az_left", rad_to_deg(row.angles.az_left_rad)},
                    {"az_right", rad_to_deg(row.angles.az_right_rad)},
                    {"pixel_left", {row.left.x(), row.left.y()}},
                    {"pixel_right", {row.right.x(), row.right.y()}},
                    {"stereo", methods}});
  }
  return Json{{"location", r.location.to_degrees()}, {"targets", rows}};
}

std::string pixel_text(const Pixel& p) { return "(" + fixed(p.x(), 3) + ", " + fixed(p.y(), 3) + ")"; }

std::string to_text(const DemoResult& r) {
  std::ostringstream text;
  text << "headkit kinematics demo: simulated PUMA at INIT (" << r.location << ")\n"
       << "Each LAB point is fixated by both eyes, projected into each image and triangulated back.\n\n"
       << column("LAB target (mm)", -20) << " " << column("alt / az_L / az_R (deg)", -28) << " "
       << column("left pixel", -20) << " " << column("right pixel", -20) << " " << column("stereo", -9) << " "
       << column("error (mm)", 11) << " " << column("depth sd (mm)", 13) << "\n";
  for (const DemoRow& row : r.rows) {
    for (std::size_t i = 0; i < row.stereo.size(); ++i) {
      const bool first = i == 0;  // the target's own columns on its first line only
      const Eigen::Vector3d& t = row.target_lab_mm;
      text << column(first ? "(" + fixed(t.x(), 0) + ", " + fixed(t.y(), 0) + ", " + fixed(t.z(), 0) + ")" : "", -20)
           << " "
           << column(first ? fixed(rad_to_deg(row.angles.alt_rad), 3) + " / " +
                                 fixed(rad_to_deg(row.angles.az_left_rad), 3) + " / " +
                                 fixed(rad_to_deg(row.angles.az_right_rad), 3)
                           : "",
                     -28)
           << " " << column(first ? pixel_text(row.left) : "", -20) << " "
           << column(first ? pixel_text(row.right) : "", -20) << " " << column(stereo_method_name(kMethods[i]), -9)
           << " " << column(scientific((row.stereo[i].point.vector() - t).norm()), 11) << " "
           << column(fixed(depth_sd_mm(row.stereo[i]), 2), 13) << "\n";
    }
  }
  text << "\nEvery target lands on the image centre (255, 255) in both eyes and comes back from each stereo\n"
          "method; depth sd is the first-order standard deviation for 1 px of noise on each pixel coordinate.\n";
  return text.str();
}

}  // namespace

void add_demo_command(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("demo", "kinematics demo: fixate LAB points from INIT, project, triangulate back");
  cmd->callback([&ctx] { ctx.print(run()); });
}

}  // namespace headkit::cli
