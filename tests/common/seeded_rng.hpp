// SPDX-License-Identifier: MIT
// Seeded random inputs for every test suite, of any layer (this header includes nothing
// of the project): a failure replays; HEADKIT_TEST_SEED overrides the seed.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <random>

namespace headkit::test {

inline std::mt19937_64 make_rng(std::uint64_t salt) {
  const char* env = std::getenv("HEADKIT_TEST_SEED");
  const std::uint64_t seed = env ? std::strtoull(env, nullptr, 10) : 20261213ULL;
  return std::mt19937_64(seed ^ (salt * 0x9E3779B97F4A7C15ULL));
}

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

}  // namespace headkit::test
