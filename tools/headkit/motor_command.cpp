// SPDX-License-Identifier: MIT
#include "motor_command.hpp"

#include <memory>
#include <string>

#include "head_link.hpp"
#include "head_report.hpp"
#include "options.hpp"

namespace headkit::cli {

void add_motor_command(CLI::App& app, Context& ctx, const char* name, const char* help, bool takes_axis,
                       MotorAction action) {
  auto axes = std::make_shared<std::string>("all");
  auto* cmd = app.add_subcommand(name, help);
  if (takes_axis) cmd->add_option("--axis", *axes, "all | alt | az-left | az-right");
  cmd->callback([&ctx, axes, action] {
    const uint8_t mask = axis_mask_named(*axes);
    auto head = connect_head(ctx, 200, GeometryCheck::skip);  // an e-stop goes first
    ctx.print(StatusResult{action(*head, mask)});
  });
}

}  // namespace headkit::cli
