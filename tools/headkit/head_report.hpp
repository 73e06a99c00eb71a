// SPDX-License-Identifier: MIT
// How the device commands print what the head reports: its status (firmware, axes,
// faults) and a move's result (that status once settled, and the settle time). The JSON
// keys are the README's contract ("The CLI").
#pragma once

#include <string>

#include "headkit/device/head_client.hpp"
#include "output.hpp"

namespace headkit::cli {

Json status_json(const device::HeadStatus& status);
std::string status_text(const device::HeadStatus& status);
// The status plus "settle_ms"; the text ends without a newline, for the caller to extend.
Json move_json(const device::MoveResult& result);
std::string move_text(const device::MoveResult& result);
// "alt 1.0000  az_left 2.0000  az_right 3.0000 deg", the order of the axes.
std::string axis_angles_text(const device::AxisAngles_deg& angles_deg, int decimals = 4);

// What status, enable, disable and stop print: the head's status.
struct StatusResult {
  device::HeadStatus status;
};
Json to_json(const StatusResult& r);
std::string to_text(const StatusResult& r);

}  // namespace headkit::cli
