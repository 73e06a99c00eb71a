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

// A link whose replies are held up on their way back (the host's reader descheduled, or an
// emulated MCU whose control clock fell behind and caught up) puts every midpoint late and
// the fitted mapping behind the MCU's clock; telemetry then maps to after its own arrival.
// CI saw that on the QEMU head under load: frames mapped 3-5 ms after they were read.
struct LopsidedLink {
  double mcu_ahead_us, drift;
  double mcu_at(double host_us) const { return mcu_ahead_us + host_us * (1.0 + drift); }
  uint32_t stamp(double host_us) const {
    return static_cast<uint32_t>(static_cast<int64_t>(mcu_at(host_us))) & 0xFFFFFFu;
  }
};

TEST(ClockSync, NoFrameMapsToAfterItsArrivalWhateverTheDelays) {
  // Random links: MCU offset and drift, pings every 100 ms whose way back is held up
  // 0-8 ms (the same for a stretch of them, as a busy spell), telemetry every 2 ms that
  // mostly comes quickly. Every telemetry stamp, once its frame has arrived, maps to no
  // later than its arrival; and the quickest of them come within a millisecond (the
  // mapping is not pushed early either).
  for (int seed = 0; seed < 40; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> ahead(0, 16.7e6), drift(-100e-6, 100e-6), quick(100, 400), holdup(0, 8000);
    const LopsidedLink link{ahead(rng), drift(rng)};
    ClockSync sync;
    double ping_back_us = holdup(rng);
    double quickest_ms = 1e9, latest_ms = -1e9;
    for (int ms = 0; ms < 6000; ms += 2) {
      const double host = ms * 1000.0;
      if (ms % 100 == 0) {
        if (ms % 1000 == 0) ping_back_us = holdup(rng);  // a new spell
        const double out = quick(rng), back = quick(rng) + ping_back_us;
        sync.arrived(link.stamp(host + out), static_cast<int64_t>(host + out + back));
        sync.add(static_cast<int64_t>(host), link.stamp(host + out), static_cast<int64_t>(host + out + back));
      }
      const double down = rng() % 10 == 0 ? holdup(rng) : quick(rng);
      const auto received = static_cast<int64_t>(host + down);
      const uint32_t stamp = link.stamp(host);
      sync.arrived(stamp, received);
      if (!sync.ready()) continue;
      const double latency_ms = (static_cast<double>(received) - sync.host_time_of_stamp(stamp, received)) / 1e3;
      if (ms > 1000) {
        quickest_ms = std::min(quickest_ms, latency_ms);
        latest_ms = std::max(latest_ms, latency_ms);
      }
      ASSERT_GE(latency_ms, -1e-3) << "seed " << seed << " at " << ms << " ms";
    }
    EXPECT_LT(quickest_ms, 1.0) << "seed " << seed;
    EXPECT_GT(latest_ms, 1.0) << "seed " << seed;  // the holdups are seen as late frames
  }
}

TEST(ClockSync, AReplyHeldUpOnItsWayBackIsCorrectedByTheFramesThatCameQuickly) {
  // The case CI met, as a fixed one: a second of pings 0.2 ms out and 6 ms back (every
  // midpoint 2.9 ms late), telemetry 0.3 ms after its stamp. Without the frames' bound
  // the mapping stays 2.9 ms behind; with it, within the telemetry's 0.3 ms.
  const LopsidedLink link{5'000'000, 0};
  ClockSync sync;
  for (int ms = 0; ms < 2000; ms += 2) {
    const double host = ms * 1000.0;
    if (ms % 100 == 0) sync.add(static_cast<int64_t>(host), link.stamp(host + 200), static_cast<int64_t>(host + 6200));
    sync.arrived(link.stamp(host), static_cast<int64_t>(host + 300));
  }
  const double truth = link.mcu_at(2'000'000);
  EXPECT_LE(truth - sync.mcu_at(2'000'000), 300.0 + 1.0);
  EXPECT_GE(truth - sync.mcu_at(2'000'000), 0.0);
  EXPECT_GE(sync.causality_raises(), 1u);
  EXPECT_NEAR(sync.causality_raised_us(), 2900.0 - 300.0, 1.0);
}

TEST(ClockSync, AnEmulatedClockThatLaggedAndCaughtUpIsFollowedByItsFrames) {
  // The QEMU head starved of CPU: for its first second its clock lags real time by 100 ms
  // (its quick exchanges then, the best of the window, say so), then it catches up. The
  // exchanges after it are slower, so the fit keeps the lag; the frames (5 ms after their
  // stamps) show the jump, and no frame maps to after its arrival. (CI, beside three busy
  // loops: frames mapped 100 ms after they were read.)
  ClockSync sync;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> slow(1000, 3000);
  for (int ms = 0; ms < 3000; ms += 2) {
    const double host = ms * 1000.0;
    const double lag = ms < 1000 ? 100'000.0 : 0.0;
    const auto stamp_at = [&](double h) { return static_cast<uint32_t>(static_cast<int64_t>(h - lag)) & 0xFFFFFFu; };
    if (ms % 100 == 0) {
      const double out = ms < 1000 ? 100.0 : slow(rng), back = ms < 1000 ? 100.0 : slow(rng);
      sync.arrived(stamp_at(host + out), static_cast<int64_t>(host + out + back));
      sync.add(static_cast<int64_t>(host), stamp_at(host + out), static_cast<int64_t>(host + out + back));
    }
    const auto received = static_cast<int64_t>(host + 5000);
    sync.arrived(stamp_at(host), received);
    ASSERT_LE(sync.host_time_of_stamp(stamp_at(host), received), static_cast<double>(received) + 1e-3) << ms;
  }
  EXPECT_NEAR(std::remainder(sync.mcu_at(3'000'000) - 3'000'000, 16777216.0), 0.0, 5000.0);  // the 24-bit circle
}

TEST(ClockSync, FramesAndExchangesFromBeforeARestartedClockDoNotHoldTheMappingUp) {
  // The MCU restarts with its clock 3 s back, or 1.5 s on: from the first exchange after
  // it, the mapping is the new clock's (the old exchanges and frames are of another epoch),
  // not a mix held up by them until the window turns over.
  for (const double shift_us : {-3'000'000.0, 1'500'000.0}) {
    ClockSync sync;
    auto exchange = [&](double host, double mcu_ahead) {
      const auto stamp = static_cast<uint32_t>(static_cast<int64_t>(host + 100 + mcu_ahead)) & 0xFFFFFFu;
      sync.arrived(stamp, static_cast<int64_t>(host + 200));
      sync.add(static_cast<int64_t>(host), stamp, static_cast<int64_t>(host + 200));
    };
    for (int k = 0; k < 100; ++k) exchange(k * 10'000.0, 4'000'000);
    exchange(100 * 10'000.0, 4'000'000 + shift_us);
    EXPECT_NEAR(sync.mcu_at(1'000'100.0) - 1'000'100.0, 4'000'000 + shift_us, 100.0) << shift_us;
    EXPECT_EQ(sync.samples(), 1u) << shift_us;
    for (int k = 101; k < 140; ++k) exchange(k * 10'000.0, 4'000'000 + shift_us);
    EXPECT_NEAR(sync.mcu_at(1'400'000.0) - 1'400'000.0, 4'000'000 + shift_us, 100.0) << shift_us;
  }
}

TEST(ClockSync, QuickFramesOnAnHonestLinkChangeNothing) {
  // Symmetric exchanges and frames that arrive after their stamps: no raise, and the
  // accuracy of the exchanges alone.
  const LopsidedLink link{1'234'567, 50e-6};
  ClockSync sync;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> delay(150, 250);
  for (int ms = 0; ms < 4000; ms += 2) {
    const double host = ms * 1000.0;
    if (ms % 20 == 0) {
      const double out = delay(rng), back = delay(rng);
      sync.add(static_cast<int64_t>(host), link.stamp(host + out), static_cast<int64_t>(host + out + back));
    }
    sync.arrived(link.stamp(host), static_cast<int64_t>(host + 150 + delay(rng)));
  }
  EXPECT_EQ(sync.causality_raises(), 0u);
  EXPECT_LT(std::abs(sync.mcu_at(4'000'000) - link.mcu_at(4'000'000)), 60.0);
}

}  // namespace
}  // namespace headkit::device
