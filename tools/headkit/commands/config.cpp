// SPDX-License-Identifier: MIT
// config show|get|set|save|erase|export|import: the head's persistent configuration.
#include "commands/commands.hpp"
#include "commands/config_commands.hpp"

namespace headkit::cli {

void add_config_command(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand(
      "config",
      "the head's persistent configuration: gains, limits, wiring, homing, geometry, camera, loop rate (needs --port, "
      "--sim or --qemu). Angle keys in degrees (alt.soft_min_deg, ..._deg_s, ..._deg_s2); set changes the head now, "
      "save keeps it across a restart");
  cmd->require_subcommand(1);
  for (auto* add : {add_config_show_command, add_config_get_command, add_config_set_command, add_config_save_command,
                    add_config_erase_command, add_config_export_command, add_config_import_command,
                    add_config_push_geometry_command}) {
    add(*cmd, ctx);
  }
}

}  // namespace headkit::cli
