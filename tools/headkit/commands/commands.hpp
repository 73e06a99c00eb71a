// SPDX-License-Identifier: MIT
// Every subcommand registers itself on the app: one file each in this folder. main.cpp
// calls add_commands().
#pragma once

#include <CLI/CLI.hpp>

#include "command.hpp"

namespace headkit::cli {

// Kinematics, no head needed.
void add_loc2tool_command(CLI::App& app, Context& ctx);
void add_tool2loc_command(CLI::App& app, Context& ctx);
void add_flange_command(CLI::App& app, Context& ctx);
void add_campos_command(CLI::App& app, Context& ctx);
void add_campos_angles_command(CLI::App& app, Context& ctx);
void add_fk_command(CLI::App& app, Context& ctx);
void add_ik_command(CLI::App& app, Context& ctx);
void add_project_command(CLI::App& app, Context& ctx);
void add_stereo_command(CLI::App& app, Context& ctx);
void add_demo_command(CLI::App& app, Context& ctx);
void add_urdf_command(CLI::App& app, Context& ctx);
// Computes, or moves the head with --port / --sim / --qemu.
void add_fixate_command(CLI::App& app, Context& ctx);
// The head's console.
void add_status_command(CLI::App& app, Context& ctx);
void add_move_command(CLI::App& app, Context& ctx);
void add_ports_command(CLI::App& app, Context& ctx);
void add_enable_command(CLI::App& app, Context& ctx);
void add_disable_command(CLI::App& app, Context& ctx);
void add_home_command(CLI::App& app, Context& ctx);
void add_stop_command(CLI::App& app, Context& ctx);
void add_look_command(CLI::App& app, Context& ctx);
void add_telemetry_command(CLI::App& app, Context& ctx);
void add_track_command(CLI::App& app, Context& ctx);
void add_bench_command(CLI::App& app, Context& ctx);
void add_tune_command(CLI::App& app, Context& ctx);
void add_flash_command(CLI::App& app, Context& ctx);
void add_bringup_command(CLI::App& app, Context& ctx);
void add_session_command(CLI::App& app, Context& ctx);
void add_calibrate_command(CLI::App& app, Context& ctx);
void add_watch_command(CLI::App& app, Context& ctx);
void add_config_command(CLI::App& app, Context& ctx);
// The arm, with --arm-port / --arm-sim.
void add_arm_command(CLI::App& app, Context& ctx);
void add_orbit_command(CLI::App& app, Context& ctx);

// All of the above, in the order `headkit --help` lists them.
void add_commands(CLI::App& app, Context& ctx);

}  // namespace headkit::cli
