// SPDX-License-Identifier: MIT
// flange X Y Z O A T [--tool X Y Z O A T]: FLANGE in LAB (4x4) from a TOOL location, with
// the TOOL transform in force (NULLTOOL unless --tool names another).
#include "commands/commands.hpp"
#include "options.hpp"
#include "results.hpp"

namespace headkit::cli {
namespace {

struct FlangeOptions {
  LocationArgs location;
  ToolOption tool;
};

MatrixResult run(const FlangeOptions& o) {
  return {"FLANGE in LAB:", flange_in_lab(o.location.location(), o.tool.transform()).matrix()};
}

}  // namespace

void add_flange_command(CLI::App& app, Context& ctx) {
  auto options = std::make_shared<FlangeOptions>();
  auto* cmd = app.add_subcommand("flange", "FLANGE in LAB (4x4) from a TOOL location (TOOL = NULLTOOL, or --tool)");
  options->location.add_positionals(cmd);
  options->tool.add_to(cmd);
  cmd->callback([&ctx, options] { ctx.print(run(*options)); });
}

}  // namespace headkit::cli
