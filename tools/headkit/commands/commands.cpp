// SPDX-License-Identifier: MIT
#include "commands/commands.hpp"

namespace headkit::cli {

void add_commands(CLI::App& app, Context& ctx) {
  for (auto* add : {add_loc2tool_command,  add_tool2loc_command,      add_flange_command,
                    add_campos_command,    add_campos_angles_command, add_fixate_command,
                    add_project_command,   add_stereo_command,        add_fk_command,
                    add_ik_command,        add_demo_command,          add_status_command,
                    add_move_command,      add_ports_command,         add_enable_command,
                    add_disable_command,   add_stop_command,          add_look_command,
                    add_bench_command,     add_telemetry_command,     add_track_command,
                    add_flash_command,     add_session_command,       add_tune_command,
                    add_bringup_command,   add_home_command,          add_config_command,
                    add_calibrate_command, add_urdf_command,          add_arm_command,
                    add_orbit_command}) {
    add(app, ctx);
  }
#ifdef HEADKIT_CLI_HAS_WATCH
  add_watch_command(app, ctx);
#endif
}

}  // namespace headkit::cli
