// SPDX-License-Identifier: MIT
// Accuracy of the fixed-point code (shared/) against the host library's double (and long
// double) results over the head's working range. Used by the tests, which hold each worst
// case to its bound, and by headkit_fixed_accuracy, which prints the table in the docs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace headkit::accuracy {

struct Measurement {
  std::string name;       // what was compared
  std::string domain;     // over which inputs
  std::uint64_t samples;  // how many
  double worst;           // largest error seen
  std::string unit;       // of the error
  double bound;           // the goal it is held to
};

// Each runs a fixed, seeded sweep (exhaustive over 16-bit inputs where the domain is
// one-dimensional, dense random elsewhere). `scale` multiplies the random sample counts.
std::vector<Measurement> measure_functions(double scale = 1.0);
std::vector<Measurement> measure_head(double scale = 1.0);

}  // namespace headkit::accuracy
