// SPDX-License-Identifier: MIT
// enable [--axis ...]: switch the motors on (clears a fault or e-stop); the axes hold.
#include "commands/commands.hpp"
#include "motor_command.hpp"

namespace headkit::cli {

void add_enable_command(CLI::App& app, Context& ctx) {
  add_motor_command(app, ctx, "enable", "switch the motors on (clears a fault or e-stop); the axes hold where they are",
                    true, [](device::HeadClient& h, uint8_t mask) { return h.enable(mask); });
}

}  // namespace headkit::cli
