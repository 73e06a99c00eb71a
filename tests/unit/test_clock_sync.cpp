// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <random>

#include "headkit/device/clock_sync.hpp"

namespace headkit::device {
namespace {

TEST(ClockSync, TracksOffsetAndDriftThroughWrapsAndSlowReplies) {
  // MCU clock: 12.345 s ahead, 80 ppm fast; links delay 150-250 us each way, and one in
  // five exchanges is held up by up to 5 ms (a busy link).
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> delay(150, 250), busy(0, 5000);
  auto mcu_clock = [](double host_us) { return 12'345'000.0 + host_us * (1.0 + 80e-6); };
  ClockSync sync;
  double worst_us = 0;
  for (int i = 0; i < 2000; ++i) {
    const double sent = i * 20'000.0;  // an exchange every 20 ms: 40 s, two 24-bit wraps
    const double out = delay(rng) + (rng() % 5 == 0 ? busy(rng) : 0);
    const double back = delay(rng) + (rng() % 5 == 0 ? busy(rng) : 0);
    const double stamp_at = sent + out;
    const uint32_t stamp = static_cast<uint32_t>(static_cast<int64_t>(mcu_clock(stamp_at))) & 0xFFFFFFu;
    sync.add(static_cast<int64_t>(sent), stamp, static_cast<int64_t>(sent + out + back));
    if (i > 100) {
      // Any moment in the window: the MCU time the fit predicts, modulo the 24 bits.
      const double t = sent + 7000;
      const double predicted = sync.mcu_at(t);
      const double truth = mcu_clock(t);
      const double err = std::remainder(predicted - truth, 16777216.0);
      worst_us = std::max(worst_us, std::abs(err));
      // A telemetry stamp maps back to the host time it was taken at.
      const uint32_t tele = static_cast<uint32_t>(static_cast<int64_t>(truth)) & 0xFFFFFFu;
      ASSERT_NEAR(sync.host_time_of_stamp(tele, static_cast<int64_t>(t + 300)), t, 120) << i;
    }
  }
  // Within the one-way delay asymmetry of the best exchanges (the +-50 us of 150-250).
  EXPECT_LT(worst_us, 60);
  EXPECT_NEAR(sync.rate(), 1.0 + 80e-6, 5e-6);
  EXPECT_LT(sync.min_rtt_us(), 350);
}

TEST(ClockSync, FitsARateOnlyFromBestExchangesASecondApart) {
  // The MCU clock runs at the host's rate. The best exchanges (1 ms round trips) all come
  // in the first 0.2 s, their one-way split drifting by 3 us each (queueing, not clock);
  // later ones are slow (4 ms) and so not used. A rate fitted from the quick cluster
  // alone (as it once was, because all exchanges together span 5 s) would be 3e-4 off,
  // 1.5 ms after 5 s; the fit must keep rate 1 until its own exchanges span a second.
  ClockSync sync;
  for (int k = 0; k < 20; ++k) {
    const double sent = k * 10'000.0, out = 500 + 3 * k, back = 500 - 3 * k;
    sync.add(static_cast<int64_t>(sent), static_cast<uint32_t>(sent + out), static_cast<int64_t>(sent + out + back));
  }
  for (int k = 3; k <= 50; ++k) {
    const double sent = k * 100'000.0;
    sync.add(static_cast<int64_t>(sent), static_cast<uint32_t>(sent + 2000), static_cast<int64_t>(sent + 4000));
  }
  EXPECT_DOUBLE_EQ(sync.rate(), 1.0);
  EXPECT_LT(std::abs(sync.mcu_at(5'000'000.0) - 5'000'000.0), 100.0);
}

TEST(ClockSync, AQuickerExchangeIsSlewedOntoNeverStepped) {
  // Two seconds of slow, lopsided exchanges (3 ms out, 1 ms back: every midpoint 1 ms
  // early), then quick ones showing the truth. The mapping must not jump (a jump is a
  // step of every streamed target's time); it moves onto the truth at <= 0.5 %.
  ClockSync sync;
  auto add = [&](double sent, double out, double back) {
    sync.add(static_cast<int64_t>(sent), static_cast<uint32_t>(sent + out), static_cast<int64_t>(sent + out + back));
  };
  for (int k = 0; k < 200; ++k) add(k * 10'000.0, 3000, 1000);
  const double before_us = 2'000'000;
  ASSERT_NEAR(sync.mcu_at(before_us) - before_us, 1000.0, 1.0);  // the lopsided fit: 1 ms off
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(0, 30);
  double previous_offset = sync.mcu_at(before_us) - before_us;
  for (int k = 0; k < 100; ++k) {
    const double sent = before_us + k * 5'000.0;
    add(sent, 50 + jitter(rng), 50);
    // Continuous at each new exchange and after it: the offset moves <= 0.5 % of the time.
    const double at = sent + 100;
    const double offset = sync.mcu_at(at) - at;
    EXPECT_LE(std::abs(offset - previous_offset), ClockSync::kSlewRate * 5'000.0 + 1.0) << k;
    previous_offset = offset;
  }
  // 0.5 s later the 1 ms is slewed out: the MCU clock is the host's, and the quick
  // exchanges' midpoints are 0-15 us late.
  EXPECT_NEAR(sync.mcu_at(2'500'000.0) - 2'500'000.0, 7.5, 10.0);
  EXPECT_NEAR(sync.slew_remaining_us(2'500'000.0), 0.0, 1e-9);
}

TEST(ClockSync, HostAtInvertsMcuAtThroughASlew) {
  ClockSync sync;
  for (int k = 0; k < 100; ++k) {
    const double sent = k * 10'000.0;
    sync.add(static_cast<int64_t>(sent), static_cast<uint32_t>(sent + 4000), static_cast<int64_t>(sent + 6000));
  }
  sync.add(1'000'000, 1'000'100, 1'000'200);  // 900 us later than the fit said: a slew
  ASSERT_GT(std::abs(sync.slew_remaining_us(1'000'300)), 500.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> host(0, 2'000'000);
  for (int i = 0; i < 10000; ++i) {
    const double h = host(rng);
    ASSERT_NEAR(sync.host_at(sync.mcu_at(h)), h, 1e-6) << h;
    ASSERT_GT(sync.mcu_at(h + 1.0), sync.mcu_at(h)) << h;  // increasing
  }
}

TEST(ClockSync, AJumpBeyondTwentyMillisecondsIsStepped) {
  // The MCU restarted its clock 50 ms on: no slewing that out over ten seconds.
  ClockSync sync;
  for (int k = 0; k < 100; ++k) {
    const double sent = k * 10'000.0;
    sync.add(static_cast<int64_t>(sent), static_cast<uint32_t>(sent + 100), static_cast<int64_t>(sent + 200));
  }
  for (int k = 100; k < 400; ++k) {
    const double sent = k * 10'000.0;
    sync.add(static_cast<int64_t>(sent), static_cast<uint32_t>(sent + 50'000 + 50), static_cast<int64_t>(sent + 100));
  }
  EXPECT_NEAR(sync.mcu_at(4'000'000.0) - 4'000'000.0, 50'000.0, 100.0);
}

}  // namespace
}  // namespace headkit::device
