// SPDX-License-Identifier: MIT
// Frame tags: empty types that name the report's coordinate systems, so that a transform
// or a point carries its frame in its type and the compiler keeps them apart.
#pragma once

#include "headkit/shared/eye.hpp"

namespace headkit {

namespace frame {
struct Lab {
  static constexpr const char* name = "LAB";
};
struct T6 {
  static constexpr const char* name = "T6";
};
struct Tool {
  static constexpr const char* name = "TOOL";
};
struct Flange {
  static constexpr const char* name = "FLANGE";
};
// The last head frame rigid in FLANGE: the eye's yaw-axis offset along the platform.
template <Eye E>
struct CamAxis {
  static constexpr const char* name = E == Eye::left ? "CamAxisL" : "CamAxisR";
};
// The camera frame: Z along the optic axis, origin at the front principal point.
template <Eye E>
struct CamPos {
  static constexpr const char* name = E == Eye::left ? "CamPosL" : "CamPosR";
};
}  // namespace frame

using frame::Flange;
using frame::Lab;
using frame::T6;
using frame::Tool;
using CamAxisL = frame::CamAxis<Eye::left>;
using CamAxisR = frame::CamAxis<Eye::right>;
using CamL = frame::CamPos<Eye::left>;
using CamR = frame::CamPos<Eye::right>;

}  // namespace headkit
