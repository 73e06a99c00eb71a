// SPDX-License-Identifier: MIT
// `headkit config ...`: the head's persistent configuration, one subcommand a file
// (config_*.cpp), registered on the `config` command by config.cpp. Angles in degrees
// (config_view.hpp).
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "command.hpp"
#include "headkit/device/head_client.hpp"

namespace headkit::cli {

void add_config_show_command(CLI::App& config, Context& ctx);
void add_config_get_command(CLI::App& config, Context& ctx);
void add_config_set_command(CLI::App& config, Context& ctx);
void add_config_save_command(CLI::App& config, Context& ctx);
void add_config_erase_command(CLI::App& config, Context& ctx);
void add_config_export_command(CLI::App& config, Context& ctx);
void add_config_import_command(CLI::App& config, Context& ctx);
void add_config_push_geometry_command(CLI::App& config, Context& ctx);

// A save's result (config save, tune --apply --save).
Json saved_json(const protocol::ConfigSaved& s);
std::string saved_text(const protocol::ConfigSaved& s);

// The head's telemetry is not needed to configure it: a slow stream.
inline constexpr uint16_t kConfigTelemetry_hz = 10;

}  // namespace headkit::cli
