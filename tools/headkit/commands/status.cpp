// SPDX-License-Identifier: MIT
// status: the head's firmware, board, protocol, axes and faults.
#include "commands/commands.hpp"
#include "head_link.hpp"
#include "head_report.hpp"

namespace headkit::cli {

void add_status_command(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("status", "the head's firmware, axes (position, state) and faults (needs --port)");
  cmd->callback([&ctx] { ctx.print(StatusResult{connect_head(ctx, 200)->status()}); });
}

}  // namespace headkit::cli
