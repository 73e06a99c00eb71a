// SPDX-License-Identifier: MIT
// An orbit about a world point, the report's section 3.2: TOOL redefined as a remote point
// (the point the head looks at), so that a VAL motion that only turns TOOL moves the head
// round the point while the wrist keeps it facing the point. The cameras are offset from
// FLANGE's axis, so the eyes still do the fine correction (hold_gaze_following).
//
// The plan: FLANGE `radius_mm` from the point, level with it, facing it (Z towards it, Y
// down), on the side where FLANGE is now; TOOL = FLANGE pushed radius_mm out along its Z,
// so TOOL's origin is the point and its axes FLANGE's; then DO MOVES to TOOL turned by
// `turn_rad` about the vertical (LAB Z) through the point: TOOL's origin stays, its
// orientation turns, and FLANGE sweeps the arc.
// Pure computation: no I/O, no thread.
#pragma once

#include "headkit/pose.hpp"
#include "headkit/val_location.hpp"

namespace headkit::arm {

struct OrbitPlan {
  Point<Lab> point;
  double radius_mm = 0, turn_rad = 0;
  Pose<Lab, Flange> start_flange;    // facing the point at the orbit's start
  Pose<T6, Tool> remote_tool;        // TOOL at the point (VAL's TOOL, relative to T6)
  ValLocation start_with_null_tool;  // the start as a location with NULLTOOL (MOVE to it first)
  ValLocation start, goal;           // TOOL's location with the remote tool: before and after the turn
  // FLANGE after turning `fraction` of the way (0 the start, 1 the goal): the ideal arc.
  Pose<Lab, Flange> flange_at(double fraction) const;
};

// InvalidArgument naming the value for a radius that is not positive and finite, a turn
// that is not finite or not under 180 deg either way, a point not finite, or FLANGE now directly above
// or below the point (no side to start from).
OrbitPlan plan_orbit(const Point<Lab>& point, double radius_mm, double turn_rad, const Pose<Lab, Flange>& flange_now);

}  // namespace headkit::arm
