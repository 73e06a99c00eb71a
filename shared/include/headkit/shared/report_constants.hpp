// SPDX-License-Identifier: MIT
// The lab constants of Brown & Rimey's report (section 13), as the single source for the
// firmware and the host. Freestanding: no library headers at all, so it builds for any
// Cortex-M and natively. Lengths in mm, angles in degrees (as the report states them),
// focal length in pixels.
#pragma once

namespace headkit::report {

// 13.1 Head constants (mm).
inline constexpr double kNeckOffset_mm = -149.2;  // pitch axis to tool axis
inline constexpr double kLeftOffset_mm = -12.7;   // tool Z axis to left camera yaw axis
inline constexpr double kRightOffset_mm = 152.4;  // tool Z axis to right camera yaw axis
inline constexpr double kAltOffset_mm = -65.1;    // camera axis to pitch (altitude) axis
inline constexpr double kAzOffset_mm = 34.9;      // nodal point to yaw (azimuth) axis

// 13.2 Camera constants.
inline constexpr double kFocal_px = 980.5;  // effective focal length
inline constexpr double kAspect = 1.289;    // pixel aspect ratio y/x (the report's s)
// The lab's 512-line digitizer puts the optical centre at pixel 255 on both axes.
inline constexpr double kCentreX_px = 255.0;
inline constexpr double kCentreY_px = 255.0;
// Measured pixels per degree near the image centre at the 134 cm standard focus distance.
// They disagree with f*pi/180 = 17.11 and f*s*pi/180 = 22.06 by about 3.5%: the report
// keeps both, so do we, under names that say which is which.
inline constexpr double kMeasuredPixelsPerDegX = 17.75;
inline constexpr double kMeasuredPixelsPerDegY = 22.79;
inline constexpr double kStandardFocusDistance_mm = 1340.0;

// 13.3 Robot constants: the TOOL location (X, Y, Z mm; O, A, T deg) at JntAng = 0.
inline constexpr double kInitX_mm = 650.0;
inline constexpr double kInitY_mm = 190.13;
inline constexpr double kInitZ_mm = 975.0;
inline constexpr double kInitO_deg = 90.0;
inline constexpr double kInitA_deg = -90.0;
inline constexpr double kInitT_deg = 0.0;

// NULLTOOL and the FLANGE tool as relative locations (X, Y, Z, O, A, T) w.r.t. T6.
inline constexpr double kNullToolOAT_deg[3] = {90.0, -90.0, 0.0};
inline constexpr double kFlangeToolOAT_deg[3] = {-180.0, 0.0, -90.0};

}  // namespace headkit::report
