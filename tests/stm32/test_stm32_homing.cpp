// SPDX-License-Identifier: MIT
// Homing on the flashed image (docs/servo.md "Homing", docs/stm32f405.md "Homing inputs"):
// the emulated head powers up at seeded random angles between its hard stops, with the
// shipped head's switches and indices (plant::head_marks); the image boots unhomed and
// refuses position targets, and a Home command finds every axis's switch edge and index
// through the modelled GPIO inputs and the encoder timers' input capture.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "headkit/protocol/head_state.hpp"
#include "headkit/protocol/units.hpp"
#include "seeded_rng.hpp"
#include "stm32_boot_fixture.hpp"

namespace headkit::stm32emu {
namespace {

using namespace test;

double load_deg(const Machine& m, int axis) { return m.wiring().plant(axis).load_angle_rad() * 180.0 / M_PI; }

// The homed starts the CI budget allows: each homing is 1-2 s of emulated time (a start
// by a stop is ~50 deg from the switch's edge at 30 deg/s), about as long in real time.
constexpr int kHomingStarts = 12;

TEST(Stm32Homing, TheImageBootsUnhomedAndRefusesASaccadeWithItsOwnFaultAndNothingMoves) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  Machine m(*image);
  HostLink host(m);
  std::string why;
  ASSERT_TRUE(start_session(m, host, &why)) << why;
  double start_deg[kAxes];
  for (int a = 0; a < kAxes; ++a) start_deg[a] = load_deg(m, a);
  protocol::TelemetryRequest t;
  t.rate_hz = 500;
  ASSERT_TRUE(host.call(t));
  send_saccade(host, kTestSaccade_deg);
  ASSERT_TRUE(m.run_for(0.05).ok());
  host.poll();
  ASSERT_FALSE(host.telemetry.empty());
  EXPECT_EQ(host.telemetry.back().homed_mask, 0) << "an incremental head homed at boot";
  ASSERT_FALSE(host.faults.empty()) << "the saccade to an unhomed head was not refused";
  for (const protocol::FaultReport& f : host.faults) {
    EXPECT_EQ(f.code, static_cast<uint8_t>(protocol::FaultCode::target_unhomed)) << protocol::fault_name(f.code);
  }
  for (int a = 0; a < kAxes; ++a) {
    EXPECT_NEAR(load_deg(m, a), start_deg[a], 0.05) << "axis " << a << " moved to a refused target";
  }
}

// From kHomingStarts seeded power-up angles anywhere between the stops, one Home command
// homes all three axes, and the home mark is the same encoder count every time: the
// plant's count at the latched index (the firmware's count plus where its timer started
// counting) and the zero the firmware sets from it.
TEST(Stm32Homing, FromRandomStartsAHomeCommandHomesAllThreeAxesToTheSameCount) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  auto rng = headkit::test::make_rng(1405);
  std::map<int64_t, int> marks[kAxes], zeros[kAxes];
  double lowest_deg[kAxes], highest_deg[kAxes], slowest_ms = 0;
  std::fill(lowest_deg, lowest_deg + kAxes, 1e9);
  std::fill(highest_deg, highest_deg + kAxes, -1e9);
  for (int trial = 0; trial < kHomingStarts; ++trial) {
    Scenario s;
    s.start_seed = rng();
    Machine m(*image, s);
    HostLink host(m);
    // The timers count from where the joints powered up (at rest until the first drive).
    int64_t boot_counts[kAxes];
    for (int a = 0; a < kAxes; ++a) {
      boot_counts[a] = m.wiring().plant(a).encoder_counts();
      lowest_deg[a] = std::min(lowest_deg[a], load_deg(m, a));
      highest_deg[a] = std::max(highest_deg[a], load_deg(m, a));
    }
    std::string why;
    ASSERT_TRUE(start_session(m, host, &why)) << why;
    ASSERT_TRUE(home_all(m, host, &why)) << "trial " << trial << ": " << why;
    ASSERT_EQ(host.homings.size(), static_cast<size_t>(kAxes));
    for (const protocol::HomeReport& r : host.homings) {
      ++marks[r.axis][r.index_counts + boot_counts[r.axis]];
      ++zeros[r.axis][r.zero_offset_counts + boot_counts[r.axis]];
      slowest_ms = std::max(slowest_ms, static_cast<double>(r.duration_ms));
      // The firmware's latched count is the plant's own count at its index, exactly.
      EXPECT_EQ(r.index_counts + boot_counts[r.axis], m.wiring().plant(r.axis).index_latch().counts)
          << "trial " << trial << " axis " << int(r.axis);
    }
    protocol::TelemetryRequest t;
    t.rate_hz = 500;
    ASSERT_TRUE(host.call(t));
    ASSERT_TRUE(m.run_for(0.01).ok());
    host.poll();
    ASSERT_FALSE(host.telemetry.empty());
    EXPECT_EQ(host.telemetry.back().homed_mask, protocol::kAllAxesMask) << "trial " << trial;
    for (int a = 0; a < kAxes; ++a) {
      // Homed, the firmware's position (the motor side) is the joint's true angle.
      const double motor_deg = m.wiring().plant(a).motor_angle_at_joint_rad() * 180.0 / M_PI;
      EXPECT_NEAR(protocol::deg_of_steps(host.telemetry.back().position[a]), motor_deg, 0.02)
          << "trial " << trial << " axis " << a;
    }
  }
  std::printf("%d homings from starts over [%.1f, %.1f], [%.1f, %.1f], [%.1f, %.1f] deg; the slowest %.0f ms\n",
              kHomingStarts, lowest_deg[0], highest_deg[0], lowest_deg[1], highest_deg[1], lowest_deg[2],
              highest_deg[2], slowest_ms);
  for (int a = 0; a < kAxes; ++a) {
    const int64_t mark_spread = marks[a].rbegin()->first - marks[a].begin()->first;
    const int64_t zero_spread = zeros[a].rbegin()->first - zeros[a].begin()->first;
    std::printf("axis %d: home mark at plant count %lld, spread %lld counts; zero spread %lld counts\n", a,
                static_cast<long long>(marks[a].begin()->first), static_cast<long long>(mark_spread),
                static_cast<long long>(zero_spread));
    EXPECT_EQ(mark_spread, 0) << "axis " << a;
    EXPECT_EQ(zero_spread, 0) << "axis " << a;
  }
  EXPECT_LE(slowest_ms, 3000.0);
}

// A cut index wire reads a steady high: no capture ever, so homing fails naming the index
// instead of homing on something else.
TEST(Stm32Homing, WithItsIndexWireCutAnAxisFailsToHomeNamingTheIndex) {
  HEADKIT_STM32_IMAGE_OR_SKIP(image);
  Scenario s;
  s.start_deg = {{-10.0, 10.0, -10.0}};
  Machine m(*image, s);
  HostLink host(m);
  m.wiring().plant(1).cut_index();
  std::string why;
  ASSERT_TRUE(start_session(m, host, &why)) << why;
  EXPECT_FALSE(home_all(m, host, &why, 1u << 1));
  const auto failed = std::find_if(host.homings.begin(), host.homings.end(),
                                   [](const protocol::HomeReport& r) { return !r.homed(); });
  ASSERT_NE(failed, host.homings.end()) << "every axis homed without axis 1's index";
  EXPECT_EQ(failed->axis, 1);
  EXPECT_EQ(failed->fault, static_cast<uint8_t>(protocol::FaultCode::index_missing))
      << protocol::fault_name(failed->fault);
}

}  // namespace
}  // namespace headkit::stm32emu
