// SPDX-License-Identifier: MIT
// enable, disable and stop have one shape: each does one thing to the head and waits for
// the state it asks for (exit 1, naming the states and faults, if it does not come), then
// prints that status.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>

#include "command.hpp"
#include "headkit/device/head_client.hpp"

namespace headkit::cli {

using MotorAction = std::function<device::HeadStatus(device::HeadClient& head, uint8_t axis_mask)>;
// `takes_axis`: the command has --axis all|alt|az-left|az-right (else the mask is all).
void add_motor_command(CLI::App& app, Context& ctx, const char* name, const char* help, bool takes_axis,
                       MotorAction action);

}  // namespace headkit::cli
