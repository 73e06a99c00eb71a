// SPDX-License-Identifier: MIT
// move ALT AZ_L AZ_R [--wait]: a saccade, checked against the head's soft limits and state
// before anything is sent, and confirmed taken by the firmware.
#include <chrono>
#include <optional>

#include "commands/commands.hpp"
#include "head_link.hpp"
#include "head_report.hpp"

namespace headkit::cli {
namespace {

struct MoveOptions {
  device::AxisAngles_deg target_deg{};
  bool wait = false;
  double tolerance_deg = 0.05;
  int timeout_ms = 3000;
};

struct MoveCommandResult {
  device::AxisAngles_deg target_deg;
  std::optional<device::MoveResult> settled;  // with --wait
};

MoveCommandResult run(const Context& ctx, const MoveOptions& o) {
  auto head = connect_head(ctx, 1000);
  enable_if_disabled(*head);
  head->move_to(o.target_deg);    // refuses a faulted or e-stopped head
  head->confirm_targets_taken();  // and a target the firmware refused
  if (!o.wait) return {o.target_deg, std::nullopt};
  return {o.target_deg, head->wait_settled(o.tolerance_deg, std::chrono::milliseconds(o.timeout_ms))};
}

Json to_json(const MoveCommandResult& r) {
  if (r.settled) return move_json(*r.settled);
  return Json{{"target_deg", r.target_deg}, {"sent", true}};
}

std::string to_text(const MoveCommandResult& r) { return r.settled ? move_text(*r.settled) + "\n" : "target sent\n"; }

}  // namespace

void add_move_command(CLI::App& app, Context& ctx) {
  auto options = std::make_shared<MoveOptions>();
  auto* cmd = app.add_subcommand("move",
                                 "a saccade to ALT AZ_L AZ_R (deg); enables the head if it is off (needs --port)");
  cmd->add_option("ALT", options->target_deg[0], "altitude, deg")->required();
  cmd->add_option("AZ_L", options->target_deg[1], "left azimuth, deg")->required();
  cmd->add_option("AZ_R", options->target_deg[2], "right azimuth, deg")->required();
  cmd->add_flag("--wait", options->wait, "wait until every axis holds within the tolerance; print settle_ms");
  cmd->add_option("--tolerance", options->tolerance_deg, "deg (with --wait)")->check(CLI::PositiveNumber);
  cmd->add_option("--timeout-ms", options->timeout_ms, "give up waiting after this long")->check(CLI::PositiveNumber);
  cmd->callback([&ctx, options] { ctx.print(run(ctx, *options)); });
}

}  // namespace headkit::cli
