// SPDX-License-Identifier: MIT
// loc2tool X Y Z O A T: TOOL in LAB (4x4) from an absolute VAL location.
#include "commands/commands.hpp"
#include "options.hpp"
#include "results.hpp"

namespace headkit::cli {

void add_loc2tool_command(CLI::App& app, Context& ctx) {
  auto location = std::make_shared<LocationArgs>();
  auto* cmd = app.add_subcommand("loc2tool", "TOOL in LAB (4x4) from an absolute VAL location X Y Z O A T");
  location->add_positionals(cmd);
  cmd->callback([&ctx, location] {
    ctx.print(MatrixResult{"TOOL in LAB:", tool_in_lab(location->location()).matrix()});
  });
}

}  // namespace headkit::cli
