// SPDX-License-Identifier: MIT
// Python's Pose: a rigid transform that carries its two frames' names, checked at run time
// where C++ checks them at compile time (Pose<To, From> in headkit/pose.hpp). Composing
// Pose(A <- B) with Pose(C <- D) needs B == C; a function that takes a pose of given
// frames refuses any other, naming both. Plain 4 x 4 arrays are still accepted where a
// typed pose is expected (the caller vouches for the frames).
#pragma once

#include <string>

#include "headkit/pose.hpp"
#include "numpy_views.hpp"

namespace headkit::python {

struct NamedPose {
  std::string to;    // the frame it maps into ("From expressed in To")
  std::string from;  // the frame it maps from
  RigidTransform transform;

  std::string label() const { return "Pose(" + to + " <- " + from + ")"; }
};

template <class To, class From>
NamedPose named(const Pose<To, From>& pose) {
  return {To::name, From::name, pose.transform()};
}

// A Pose of the expected frames, or a 4 x 4 rigid matrix. `what` names the argument.
RigidTransform transform_of(const py::object& pose_or_matrix, const char* to, const char* from, const char* what);

template <class To, class From>
Pose<To, From> typed_pose(const py::object& pose_or_matrix, const char* what) {
  return Pose<To, From>(transform_of(pose_or_matrix, To::name, From::name, what));
}

}  // namespace headkit::python
