// SPDX-License-Identifier: MIT
// Batches through the library's kernels, shared by the free functions and RobotConfig.
#pragma once

#include <string>

#include "headkit/camera.hpp"
#include "headkit/head_geometry.hpp"
#include "headkit/stereo.hpp"
#include "numpy_views.hpp"

namespace headkit::python {

// Points (N, 3) of the frame world_to_camera maps from, to pixels (N, 2); BehindCamera
// names the first point that has none.
Array project_through(const Intrinsics& camera, const RigidTransform& world_to_camera, const Array& points);

// Pixels (N, 2) in each eye to points (N, 3) in FLANGE, or in the frame to_frame maps
// FLANGE into; NaN rows where a point cannot be placed.
Array triangulate_through(const StereoRig& rig, const Array& left, const Array& right, const std::string& method,
                          const RigidTransform* to_frame);

// (alt, az_left, az_right) radians as a tuple.
py::tuple angles_tuple(const HeadAngles& a);

}  // namespace headkit::python
