// SPDX-License-Identifier: MIT
// Prints the fixed-point accuracy table (Markdown) that docs/fixed-point.md carries:
//   build/release/tests/fixed_accuracy/headkit_fixed_accuracy [scale]
#include <cstdio>
#include <cstdlib>

#include "measure.hpp"

int main(int argc, char** argv) {
  const double scale = argc > 1 ? std::atof(argv[1]) : 1.0;
  std::printf("| computation | inputs | samples | worst error | goal |\n|---|---|---|---|---|\n");
  for (const auto& group : {headkit::accuracy::measure_functions(scale), headkit::accuracy::measure_head(scale)}) {
    for (const auto& m : group) {
      std::printf("| %s | %s | %llu | %.3g %s | %s%.3g %s |\n", m.name.c_str(), m.domain.c_str(),
                  static_cast<unsigned long long>(m.samples), m.worst, m.unit.c_str(),
                  m.bound == 0 ? "= " : "<= ", m.bound, m.unit.c_str());
    }
  }
  return 0;
}
