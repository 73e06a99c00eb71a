// SPDX-License-Identifier: MIT
// OscillationMonitor on synthetic following errors: a loop ringing at tens of Hz is found
// within its window; a saccade's single overshoot, slow tracking error and noise inside
// the band are not.
#include <gtest/gtest.h>

#include <cmath>

#include "headkit/firmware/oscillation_monitor.hpp"
#include "headkit/shared/pi.hpp"

namespace headkit::firmware {
namespace {

constexpr float kBand_rad = 0.15f * kPi_f / 180.0f;
constexpr double kTick_s = 1e-4;

// Ticks until the monitor fires on error(t), or -1 within `seconds`.
template <class F>
int ticks_to_fire(F error, double seconds) {
  OscillationMonitor m;
  m.configure(kBand_rad, 8, 2000);  // the shipped: 8 half-cycles within 200 ms at 10 kHz
  for (int i = 0; i < seconds / kTick_s; ++i) {
    if (m.update(static_cast<float>(error(i * kTick_s)))) return i;
  }
  return -1;
}

TEST(OscillationMonitor, ARingingLoopIsFoundWithinItsWindow) {
  for (double hz : {25.0, 60.0, 200.0, 800.0}) {
    const int t = ticks_to_fire([&](double s) { return 3 * kBand_rad * std::sin(2 * kPi * hz * s); }, 1.0);
    ASSERT_GT(t, 0) << hz;
    EXPECT_LE(t * kTick_s, 8 / (2 * hz) + 1 / hz) << hz;  // eight half-cycles and a little
  }
}

TEST(OscillationMonitor, OneOvershootSlowTrackingErrorAndNoiseInsideTheBandAreNot) {
  // A saccade's overshoot: one swing past the band and back, decaying.
  EXPECT_EQ(ticks_to_fire([](double s) { return 2 * kBand_rad * std::exp(-s / 0.01) * std::cos(2 * kPi * 20 * s); }, 1),
            -1);
  // Pursuit of a 2 Hz target with a lag beyond the band: swings, but slower than the window.
  EXPECT_EQ(ticks_to_fire([](double s) { return 2 * kBand_rad * std::sin(2 * kPi * 2 * s); }, 5), -1);
  // Fast noise inside the band.
  EXPECT_EQ(ticks_to_fire([](double s) { return 0.9 * kBand_rad * std::sin(2 * kPi * 900 * s); }, 1), -1);
}

}  // namespace
}  // namespace headkit::firmware
