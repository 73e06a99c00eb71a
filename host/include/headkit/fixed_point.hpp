// SPDX-License-Identifier: MIT
// The firmware's fixed-point path (shared/), run from the host: the same code, bit for bit,
// that the head controller runs, with the host's types in and out, so a vision program can
// see exactly what the firmware will do and how far it is from the double result.
#pragma once

#include "headkit/camera.hpp"
#include "headkit/head_geometry.hpp"
#include "headkit/shared/head_fixed.hpp"

namespace headkit {

// Conversions to the firmware's formats (Q15.16 mm and px, Q1.30, binary angles). Values
// out of range saturate; an asymmetric aiming range has no fixed-point form (the firmware
// holds |alt| <= max) and throws InvalidArgument.
fx::HeadGeometry to_fixed(const HeadGeometry& head);
fx::Camera to_fixed(const Intrinsics& camera);
fx::Vec3mm to_fixed(const Point<Flange>& point);
Point<Flange> from_fixed(const fx::Vec3mm& point);
HeadAngles from_fixed(const fx::HeadAngles& angles);
Pixel from_fixed(const fx::Pixel& pixel);

// fixate() through the fixed-point code; throws Unreachable with the firmware's reason.
HeadAngles fixate_fixed(const HeadGeometry& head, const Point<Flange>& target);

// project() through the fixed-point code; throws BehindCamera.
Pixel project_fixed(const HeadGeometry& head, const Intrinsics& camera, Eye eye, double alt_rad, double az_rad,
                    const Point<Flange>& point);

}  // namespace headkit
