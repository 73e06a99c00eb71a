// SPDX-License-Identifier: MIT
// stop: the e-stop, latched until `enable`.
#include "commands/commands.hpp"
#include "motor_command.hpp"

namespace headkit::cli {

void add_stop_command(CLI::App& app, Context& ctx) {
  add_motor_command(app, ctx, "stop",
                    "emergency stop: every axis decelerates to rest at its limit, then its winding is shorted "
                    "(braked, unpowered), latched until `enable`",
                    false, [](device::HeadClient& h, uint8_t) { return h.estop(); });
}

}  // namespace headkit::cli
