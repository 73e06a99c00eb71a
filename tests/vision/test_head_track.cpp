// SPDX-License-Identifier: MIT
// The head's angles between telemetry frames: interpolated exactly, unknown outside what
// the ring holds, and started afresh on a clock step back.
#include <gtest/gtest.h>

#include "headkit/device/head_track.hpp"
#include "seeded_rng.hpp"

namespace headkit::device {
namespace {

HeadAngles angles_of(double t_us) { return {1e-6 * t_us, -2e-6 * t_us, 0.5 + 3e-7 * t_us}; }  // linear in time

TEST(HeadTrack, InterpolatesLinearMotionExactlyAndKnowsNothingOutsideItsFrames) {
  auto rng = test::make_rng(1801);
  for (int trial = 0; trial < 50; ++trial) {
    HeadTrack track(64);
    double t = test::uniform(rng, -1e6, 1e6);
    std::vector<double> stamps;
    const int frames = 10 + static_cast<int>(rng() % 200);
    for (int i = 0; i < frames; ++i) {
      t += test::uniform(rng, 100, 3000);  // irregular, as telemetry arrives
      stamps.push_back(t);
      track.add(t, angles_of(t));
    }
    const std::size_t kept = std::min<std::size_t>(stamps.size(), 64);
    const double oldest = stamps[stamps.size() - kept], newest = stamps.back();
    ASSERT_EQ(*track.newest_us(), newest);
    for (int q = 0; q < 100; ++q) {
      const double at = test::uniform(rng, oldest, newest);
      const auto a = track.at(at);
      ASSERT_TRUE(a) << at;
      EXPECT_NEAR(a->alt_rad, angles_of(at).alt_rad, 1e-9);
      EXPECT_NEAR(a->az_left_rad, angles_of(at).az_left_rad, 1e-9);
      EXPECT_NEAR(a->az_right_rad, angles_of(at).az_right_rad, 1e-9);
    }
    EXPECT_FALSE(track.at(oldest - 1)) << "older than the ring holds";
    EXPECT_FALSE(track.at(newest + 1)) << "not received yet";
    EXPECT_FALSE(track.at(NAN));
  }
}

TEST(HeadTrack, AStepBackOfTheClockDropsOnlyWhatItOverlapsAndRepeatsAreIgnored) {
  HeadTrack track;
  EXPECT_FALSE(track.at(0));
  for (int i = 0; i < 10; ++i) track.add(1000.0 * i, angles_of(1000.0 * i));
  track.add(9000, HeadAngles{9, 9, 9});  // a repeat of the newest
  EXPECT_NEAR(track.at(9000)->alt_rad, angles_of(9000).alt_rad, 1e-12);
  track.add(6500, angles_of(6500));  // the mapping stepped back 2.5 ms
  EXPECT_EQ(*track.newest_us(), 6500);
  EXPECT_FALSE(track.at(8000)) << "angles from after the step are gone";
  ASSERT_TRUE(track.at(3000)) << "angles from before it stay";
  EXPECT_NEAR(track.at(6200)->az_left_rad, angles_of(6200).az_left_rad, 1e-12);
  EXPECT_EQ(*track.oldest_us(), 0);
  track.clear();
  EXPECT_FALSE(track.newest_us());
  EXPECT_FALSE(track.oldest_us());
}

TEST(HeadTrack, AGapInTheTelemetryIsNotInterpolatedAcross) {
  HeadTrack track(64, 50000);
  track.add(0, angles_of(0));
  track.add(40000, angles_of(40000));
  track.add(140000, angles_of(140000));  // 100 ms without telemetry
  EXPECT_TRUE(track.at(20000));
  EXPECT_FALSE(track.at(90000));
  EXPECT_TRUE(track.at(140000));
}

}  // namespace
}  // namespace headkit::device
