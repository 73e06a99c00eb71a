// SPDX-License-Identifier: MIT
// Internal: the per-point arithmetic of the three stereo methods, written over blocks of
// points in structure-of-arrays form with no branches, so the compiler keeps several
// points in flight and vectorizes them. StereoRig fills the constants (StereoKernel, in
// headkit/stereo.hpp) once per head configuration.
#pragma once

#include "headkit/stereo.hpp"

namespace headkit::detail {

inline constexpr int kStereoBlock = 32;

// Pixels are interleaved (x, y) per point; points are written (x, y, z) per point; a
// point that is not ok gets NaNs. stereo_block solves kStereoBlock points at once.
void stereo_one(const StereoKernel& k, StereoMethod method, const double* left_xy, const double* right_xy,
                double* points_xyz, StereoStatus* status);
void stereo_block(const StereoKernel& k, StereoMethod method, const double* left_xy, const double* right_xy,
                  double* points_xyz, StereoStatus* status);

}  // namespace headkit::detail
