// SPDX-License-Identifier: MIT
// fk J1 ... J6 [--tool X Y Z O A T]: PUMA forward kinematics, the TOOL location from joint
// angles, with the TOOL transform in force (NULLTOOL unless --tool names another).
#include "commands/commands.hpp"
#include "options.hpp"
#include "results.hpp"

namespace headkit::cli {
namespace {

struct FkOptions {
  std::array<double, 6> joints_deg{};
  ToolOption tool;
};

LocationResult run(const FkOptions& o) {
  return {location_from_joints(PumaParameters::puma760(), JointAngles::from_degrees(o.joints_deg), o.tool.transform())};
}

}  // namespace

void add_fk_command(CLI::App& app, Context& ctx) {
  auto options = std::make_shared<FkOptions>();
  auto* cmd = app.add_subcommand("fk",
                                 "PUMA forward kinematics: TOOL location from joint angles J1..J6 (TOOL = "
                                 "NULLTOOL, or --tool)");
  for (std::size_t i = 0; i < 6; ++i) {
    cmd->add_option("J" + std::to_string(i + 1), options->joints_deg[i], "deg")->required();
  }
  options->tool.add_to(cmd);
  cmd->callback([&ctx, options] { ctx.print(run(*options)); });
}

}  // namespace headkit::cli
