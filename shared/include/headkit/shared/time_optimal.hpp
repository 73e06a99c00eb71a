// SPDX-License-Identifier: MIT
// How fast a rest-to-rest move can be: the bounds saccades are measured against.
// Freestanding (no libm); reentrant, no allocation.
#pragma once

#include "headkit/shared/drive_model.hpp"

namespace headkit::drive {

// The shortest rest-to-rest time (s) for a move of `distance_rad` within `limits`: a
// triangle while the peak speed stays under the limit, else a trapezoid.
float time_optimal_duration_s(float distance_rad, const MotionLimits& limits);

// The shortest time (s) the drive itself allows for a rest-to-rest move of
// `distance_rad`: full current (or whatever the supply leaves after the back-EMF) to
// accelerate, full braking current to stop, friction against it both ways; integrated
// over `steps` equal pieces of the path (4000 keeps it within 0.1 % at 1-90 deg).
float time_optimal_bound_s(const AxisModel& model, float distance_rad, int steps = 4000);

}  // namespace headkit::drive
