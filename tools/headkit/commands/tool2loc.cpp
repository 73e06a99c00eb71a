// SPDX-License-Identifier: MIT
// tool2loc m00 ... m33: the VAL location X Y Z O A T of a TOOL-in-LAB matrix.
#include "commands/commands.hpp"
#include "options.hpp"
#include "results.hpp"

namespace headkit::cli {

void add_tool2loc_command(CLI::App& app, Context& ctx) {
  auto matrix = std::make_shared<MatrixArgs>();
  auto* cmd = app.add_subcommand("tool2loc",
                                 "VAL location X Y Z O A T of a TOOL-in-LAB matrix (16 numbers, row-major)");
  matrix->add_positionals(cmd);
  cmd->callback([&ctx, matrix] {
    const auto tool = Pose<Lab, Tool>::from_matrix(matrix->matrix(), kTypedRotationTolerance);
    ctx.print(LocationResult{location_of(tool)});
  });
}

}  // namespace headkit::cli
