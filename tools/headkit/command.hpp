// What every subcommand shares: the parsed --json flag and a way to finish with a result.
#pragma once

#include <CLI/CLI.hpp>
#include <array>
#include <functional>
#include <memory>
#include <iostream>
#include <string>

#include "headkit/device/head_client.hpp"
#include "output.hpp"

namespace headkit::cli {

struct Context {
  bool json = false;
  std::string port;  // --port: the head's serial port or pty
  bool sim = false, qemu = false;  // --sim / --qemu: start a simulated head instead
  bool device() const { return !port.empty() || sim || qemu; }
  // Prints the JSON document with --json, else the text.
  void emit(const Json& document, const std::string& text) const {
    if (json) {
      std::cout << document.dump() << "\n";
    } else {
      std::cout << text;
    }
  }
};

// Each group of subcommands registers itself on the app.
void add_kinematics_commands(CLI::App& app, Context& ctx);
void add_vision_commands(CLI::App& app, Context& ctx);
void add_demo_command(CLI::App& app, Context& ctx);
void add_device_commands(CLI::App& app, Context& ctx);
void add_stream_commands(CLI::App& app, Context& ctx);
void add_flash_command(CLI::App& app, Context& ctx);
void add_session_command(CLI::App& app, Context& ctx);
void add_tune_command(CLI::App& app, Context& ctx);
// The head named by --port, or the one --sim / --qemu started (once per process).
std::unique_ptr<device::HeadClient> connect_head(const Context& ctx, uint16_t telemetry_hz);
// Whether any axis is switched off (the commands that move the head enable it first).
bool any_disabled(const device::HeadStatus& status);
// What connect_head() talks to, in words (the simulator started, or the port).
std::string connected_head_description(const Context& ctx);
// `fixate` with a head (--port, --sim, --qemu): aim, move, wait, report each eye's error.
void fixate_with_head(const Context& ctx, const std::array<double, 3>& flange_point_mm);

// Tolerances for matrices typed or pasted on the command line (printed to 6 decimals).
inline constexpr double kTypedRotationTolerance = 1e-5;
inline constexpr double kTypedPositionTolerance_mm = 1e-4;

}  // namespace headkit::cli
