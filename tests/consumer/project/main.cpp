// SPDX-License-Identifier: MIT
// A vision program's first steps with the installed package: fixate a LAB point from the
// INIT location and triangulate it back. Exits 0 only if it comes back.
#include <headkit/headkit.hpp>
#include <iostream>

int main() {
  using namespace headkit;
  RobotConfig robot;
  const Point<Lab> target(700, 1500, 900);
  robot.move_head(fixate(robot.head().geometry(), robot.lab_in_flange() * target));
  const Intrinsics camera;
  const Pixel left = project(camera, robot.camera_in_lab<Eye::left>(), target);
  const Pixel right = project(camera, robot.camera_in_lab<Eye::right>(), target);
  const StereoPoint s = robot.head().stereo_rig().triangulate(StereoMethod::optimal, left, right);
  const double error_mm = (robot.flange_in_lab() * s.point - target).norm();
  std::cout << "consumer: error " << error_mm << " mm\n";
  return error_mm < 1e-6 ? 0 : 1;
}
