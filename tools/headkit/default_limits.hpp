// SPDX-License-Identifier: MIT
// The soft limits every head this project ships starts with (the firmware's default head
// configuration; a head reports its own in the handshake, HeadClient::min_deg / max_deg).
// The CLI checks against these only when no head is attached: a computed `fixate` says
// whether the head would take its angles. tests/cli holds them to what headkit-sim reports.
#pragma once

#include <array>
#include <string>

#include "headkit/device/head_client.hpp"

namespace headkit::cli {

struct AxisRange_deg {
  const char* axis;
  double min_deg, max_deg;
};

inline constexpr std::array<AxisRange_deg, device::kHeadAxes> kDefaultSoftLimits_deg{
    {{"alt", -45.0, 45.0}, {"az_left", -40.0, 40.0}, {"az_right", -40.0, 40.0}}};

// "" when every angle is within its default limit, else a sentence naming each one beyond.
std::string beyond_default_limits(const device::AxisAngles_deg& angles_deg);

}  // namespace headkit::cli
