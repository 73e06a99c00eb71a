// SPDX-License-Identifier: MIT
// Compiled once per HEADKIT_CASE. Case 0 is the control and must compile; every other
// case mixes frames (or fixed-point units) and must be rejected by the compiler
// (tests/compile_fail/CMakeLists.txt).
#include "headkit/headkit.hpp"
#include "headkit/shared/fixed.hpp"

using namespace headkit;

int main() {
  const Pose<Lab, Flange> flange;
  const Pose<Flange, CamL> left_in_flange;
  const Pose<Lab, CamL> left_in_lab_wrong_inner;
  const Point<CamL> seen_by_left(0, 0, 1000);
#if HEADKIT_CASE == 0
  const Pose<Lab, CamL> left_in_lab = flange * left_in_flange;  // FLANGE meets FLANGE
  const Point<Lab> p = left_in_lab * seen_by_left;
  return p.z() > 0 ? 0 : 1;
#elif HEADKIT_CASE == 1
  // LAB->FLANGE composed with a LAB->CamL pose: the inner frames are FLANGE and LAB.
  const auto nonsense = flange * left_in_lab_wrong_inner;
  return nonsense.matrix()(0, 0) > 0;
#elif HEADKIT_CASE == 2
  // A camera-frame point pushed through the FLANGE-in-LAB transform.
  const Point<Lab> p = flange * seen_by_left;
  return p.z() > 0;
#elif HEADKIT_CASE == 3
  // A result in LAB stored as a point in FLANGE.
  const Point<Flange> p = (flange * left_in_flange) * seen_by_left;
  return p.z() > 0;
#elif HEADKIT_CASE == 4
  // Fixed point: millimetres plus pixels.
  const auto nonsense = fx::Millimetres::from_double(1) + fx::Pixels::from_double(2);
  return nonsense.raw;
#endif
}
