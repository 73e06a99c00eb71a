// SPDX-License-Identifier: MIT
// Holds every fixed-point computation to its accuracy goal over its sweep (the same sweeps
// headkit_fixed_accuracy prints for the docs).
#include <gtest/gtest.h>

#include "measure.hpp"

namespace headkit::accuracy {
namespace {

void expect_within_bounds(const std::vector<Measurement>& ms) {
  for (const Measurement& m : ms) {
    EXPECT_GT(m.samples, 1000u) << m.name;
    EXPECT_LE(m.worst, m.bound) << m.name << " over " << m.domain << ": worst " << m.worst << " " << m.unit;
  }
}

TEST(FixedAccuracy, ElementaryFunctionsMeetTheirGoals) { expect_within_bounds(measure_functions(0.25)); }
TEST(FixedAccuracy, HeadGeometryMeetsItsGoals) { expect_within_bounds(measure_head(0.25)); }

}  // namespace
}  // namespace headkit::accuracy
