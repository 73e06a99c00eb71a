// SPDX-License-Identifier: MIT
// VAL locations (X, Y, Z, O, A, T) and the TOOL, T6, NULLTOOL and FLANGE frames (report
// sections 3, 7 and 9, corrected as docs/conventions.md records).
//
// Absolute location (TOOL in LAB):  Trans(X,Y,Z) Rz(-90) Ry(90) Rx(-O) Ry(A) Rz(T)
// Relative location (TOOL in T6):   Trans(X,Y,Z)                Rx(-O) Ry(A) Rz(T)
// The report writes the translation last; X, Y, Z is the TOOL origin, so it is leftmost.
// Rz(-90) Ry(90) Rx(-O) Ry(A) Rz(T) equals Rz(O-90) Ry(A+90) Rz(T), a Z-Y-Z Euler form,
// which is how the inverse is taken: A in [-90, 90], O and T in (-180, 180]. At A = +-90
// (gimbal lock: only O+T or O-T is defined) T is reported as 0, as VAL does at JntAng = 0.
#pragma once

#include <array>
#include <ostream>

#include "headkit/pose.hpp"

namespace headkit {

struct ValLocation {
  double x_mm = 0, y_mm = 0, z_mm = 0;
  double o_rad = 0, a_rad = 0, t_rad = 0;

  static ValLocation from_degrees(double x_mm, double y_mm, double z_mm, double o_deg, double a_deg, double t_deg);
  static ValLocation from_degrees(const std::array<double, 6>& xyzoat);
  // (X, Y, Z mm, O, A, T deg), VAL's own units.
  std::array<double, 6> to_degrees() const;
};

// The report's INIT location, (650, 190.13, 975, 90, -90, 0): TOOL at JntAng = 0.
ValLocation init_location();

// Absolute form: the TOOL frame in LAB that a location names, and its inverse.
Pose<Lab, Tool> tool_in_lab(const ValLocation& absolute);
ValLocation location_of(const Pose<Lab, Tool>& tool_in_lab);

// Relative form: a tool transform (the report's A7, VAL's TOOL command) w.r.t. T6.
Pose<T6, Tool> tool_transform(const ValLocation& relative);
ValLocation relative_location_of(const Pose<T6, Tool>& tool_in_t6);

// VAL's default tool, the relative location (0, 0, 0, 90, -90, 0). At JntAng = 0 it
// makes TOOL parallel to LAB.
Pose<T6, Tool> null_tool();
ValLocation null_tool_location();

// FLANGE w.r.t. T6: the relative location (0, 0, 0, -180, 0, -90). X right, Y down, Z
// out of the head's face.
Pose<T6, Flange> flange_in_t6();
ValLocation flange_tool_location();

// The report's A8, FLANGE w.r.t. the current TOOL: Rot_x(-90) for NULLTOOL, identity for
// TOOL = FLANGE, and tool^-1 * FLANGE for any other tool.
Pose<Tool, Flange> flange_in_tool(const Pose<T6, Tool>& tool_in_t6);

// T6 in LAB from TOOL in LAB and the tool transform in force.
Pose<Lab, T6> t6_in_lab(const Pose<Lab, Tool>& tool_in_lab, const Pose<T6, Tool>& tool_in_t6);

// FLANGE in LAB from a TOOL location (the report's Loc_To_FLANGE) and the tool in force.
Pose<Lab, Flange> flange_in_lab(const ValLocation& tool_location, const Pose<T6, Tool>& tool_in_t6);

std::ostream& operator<<(std::ostream& os, const ValLocation& loc);

}  // namespace headkit
