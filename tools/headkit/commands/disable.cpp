// SPDX-License-Identifier: MIT
// disable [--axis ...]: bring the axes to rest, then release their motors.
#include "commands/commands.hpp"
#include "motor_command.hpp"

namespace headkit::cli {

void add_disable_command(CLI::App& app, Context& ctx) {
  add_motor_command(app, ctx, "disable",
                    "bring the axes to rest, then switch their motors off (they can be turned by hand)", true,
                    [](device::HeadClient& h, uint8_t mask) { return h.disable(mask); });
}

}  // namespace headkit::cli
