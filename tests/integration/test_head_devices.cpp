// SPDX-License-Identifier: MIT
// The host against the real firmware core in another process: headkit-sim on a pty and
// the Cortex-M4 image under qemu-system-arm on a pty, through the same tests. Protocol
// and servo: handshake, a saccade settling on time, limits refused on both sides, the
// link lost mid-saccade, garbage on the line during motion, a host of another schema.
// The QEMU half needs the image (built by the Cortex-M4 cross build; tools/test.sh builds
// it first and sets HEADKIT_REQUIRE_QEMU=1, so there a missing image fails).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <thread>

#include "board_clock.hpp"
#include "head_device_fixture.hpp"
#include "headkit/device/gaze_hold.hpp"
#include "headkit/device/head_client.hpp"
#include "headkit/protocol/units.hpp"
#include "headkit/robot_state.hpp"

namespace headkit::device {
namespace {

using namespace std::chrono_literals;

// Waits, polling, for `done` up to `within` (the head's time may run slower than the host's
// on a starved emulator: no fixed sleep stands for it).
template <class Done>
bool eventually(Done done, std::chrono::milliseconds within = 3s) {
  const auto deadline = std::chrono::steady_clock::now() + within;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

TEST_P(HeadDevice, IdentifiesItselfWithTheSameSchemaAndThreeAxes) {
  auto head = connect_unhomed();
  EXPECT_TRUE(head->session().schema_matches());
  const HeadStatus st = head->status();
  EXPECT_EQ(st.board, GetParam() == DeviceProcess::Kind::sim ? "headkit-sim" : "qemu-an386");
  EXPECT_EQ(st.loop_rate_hz, 10000u);
  EXPECT_EQ(st.axes[0].name, "alt");
  EXPECT_EQ(st.axes[2].name, "az_right");
  for (const auto& a : st.axes) EXPECT_EQ(a.state, protocol::AxisState::disabled);
  for (const auto& a : st.axes) EXPECT_FALSE(a.homed) << a.name << ": it powered up somewhere";
  EXPECT_NEAR(head->max_deg(1), 40.0, 1e-6);
}

// The settle time is the quickest of three like saccades: the QEMU head's control time
// skips what it cannot catch up after the emulator stalls (the host was busy), and one
// such stall inside a saccade reads as a slow settle (CI saw 91 ms so beside a compile).
// A head that is really slow is slow every time. A starved emulator may also drop telemetry
// (its UART's queue full after a catch-up): a trial that lost frames has a settle time
// read from the frames around the gap (CI's busy machine once read 1 ms), so the lower
// bound holds only for trials that lost none.
TEST_P(HeadDevice, ASaccadeSettlesWithinTheTarget) {
  auto head = connect();
  head->enable();
  double quickest_ms = 1e9;
  for (int trial = 0; trial < 3; ++trial) {
    head->move_to({0, 0, 0});
    head->wait_settled(0.05);
    const uint32_t lost_before = head->session().telemetry_lost();
    const BoardClockReading before = read_board_clock(*head);
    head->move_to({10, -10, 20});
    const MoveResult r = head->wait_settled(0.05);
    const double skipped = skipped_ms(*head, before);
    if (skipped > kSkippedTolerance_ms) {
      std::printf("trial %d: the board skipped %.1f ms; its settle (%.1f ms) is not the head's\n", trial, skipped,
                  r.settle_ms);
    } else {
      quickest_ms = std::min(quickest_ms, r.settle_ms);
    }
    if (head->session().telemetry_lost() == lost_before) {
      EXPECT_GT(r.settle_ms, 30.0) << "trial " << trial << ": no faster than the plant allows";
    } else {
      std::printf("trial %d: telemetry lost during the saccade; its settle (%.1f ms) not bounded below\n", trial,
                  r.settle_ms);
    }
    EXPECT_NEAR(r.final.axes[0].position_deg, 10, 0.05);
    EXPECT_NEAR(r.final.axes[1].position_deg, -10, 0.05);
    EXPECT_NEAR(r.final.axes[2].position_deg, 20, 0.05);
  }
  if (quickest_ms < 1e9) {
    EXPECT_LE(quickest_ms, 70.0);  // 20 deg on az_right: <= 70 ms
  }
}

TEST_P(HeadDevice, ATargetBeyondALimitIsRefusedByTheHostAndByTheFirmware) {
  auto head = connect();
  head->enable();
  const double az_left_deg = head->status().axes[1].position_deg;
  try {
    head->move_to({0, 41, 0});
    FAIL() << "a 41 deg azimuth must be refused";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("az_left target 41"), std::string::npos) << e.what();
  }
  // Sent anyway, bypassing the host's check: the firmware refuses it and reports it.
  protocol::AxisTargets t;
  t.angle[1] = steps_of_deg(41);
  head->session().send_setpoint(t);
  bool rejected = false;
  EXPECT_TRUE(eventually([&] {
    for (const auto& f : head->session().take_fault_reports()) {
      rejected |= f.code == static_cast<uint8_t>(protocol::FaultCode::target_rejected) && f.axis == 1;
    }
    return rejected;
  })) << "no target_rejected report for az_left";
  std::this_thread::sleep_for(100ms);  // and it stays where it was
  EXPECT_NEAR(head->status().axes[1].position_deg, az_left_deg, 0.01);
}

TEST_P(HeadDevice, LinkLostMidSaccadeStopsTheHeadUnderControl) {
  {
    auto head = connect();
    head->enable();
    protocol::SetTrajectory slow;  // 30 deg at 40 deg/s: most of a second
    slow.axis = 2;
    slow.max_velocity = protocol::steps_per_ms_of_dps(40.0);
    slow.max_acceleration = protocol::steps_per_ms2_of_dps2(2000.0);
    head->session().command(slow);
    head->move_to({0, 0, 30});
    ASSERT_TRUE(eventually([&] { return head->status().axes[2].state == protocol::AxisState::moving; }))
        << "the saccade never began";
    std::this_thread::sleep_for(100ms);
  }  // the host goes away mid-saccade: no more frames, not even keepalives
  std::this_thread::sleep_for(700ms);
  auto head = connect();
  HeadStatus st = head->status();
  EXPECT_TRUE(eventually([&] {
    st = head->status();
    return st.axes[2].state == protocol::AxisState::holding;
  })) << "az_right "
      << protocol::axis_state_name(static_cast<uint8_t>(st.axes[2].state));
  EXPECT_LT(st.axes[2].position_deg, 25.0);  // stopped: at 40 deg/s it would be at 30 by now
  EXPECT_GT(st.axes[2].position_deg, 5.0);
  // At rest: it stays where it stopped. (One frame's velocity is no test of that: the
  // encoder observer's estimate flickers by a degree per second as a count comes and goes.)
  std::this_thread::sleep_for(200ms);
  EXPECT_NEAR(head->status().axes[2].position_deg, st.axes[2].position_deg, 0.01);
}

TEST_P(HeadDevice, GarbageOnTheLineDuringMotionIsCountedAndChangesNothing) {
  auto head = connect();
  head->enable();
  const protocol::Stats before = head->session().request_stats();
  // A second writer on the same pty: bursts of random bytes, each ending in a delimiter.
  const int fd = ::open(device_->port().c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd, 0);
  std::mt19937 rng(7);
  const BoardClockReading clock_before = read_board_clock(*head);
  head->move_to({-15, 12, -12});
  for (int i = 0; i < 20; ++i) {
    uint8_t junk[24];
    for (auto& b : junk) b = static_cast<uint8_t>(rng() | 1);  // no zero inside a burst
    junk[23] = 0;
    ASSERT_EQ(::write(fd, junk, sizeof junk), static_cast<ssize_t>(sizeof junk));
    std::this_thread::sleep_for(2ms);
  }
  ::close(fd);
  const MoveResult r = head->wait_settled(0.05);
  const double skipped = skipped_ms(*head, clock_before);
  if (skipped <= kSkippedTolerance_ms) {
    EXPECT_LE(r.settle_ms, 70.0);
  } else {
    std::printf("the board skipped %.1f ms; the settle (%.1f ms) is not the head's\n", skipped, r.settle_ms);
  }
  EXPECT_NEAR(r.final.axes[0].position_deg, -15, 0.05);
  const protocol::Stats after = head->session().request_stats();
  const uint32_t bad = (after.rx_bad_crc + after.rx_bad_stuffing + after.rx_too_short) -
                       (before.rx_bad_crc + before.rx_bad_stuffing + before.rx_too_short);
  EXPECT_GE(bad, 15u);  // most bursts were seen and counted (some may merge with a frame)
}

TEST_P(HeadDevice, AHostOfAnotherSchemaCannotEnableTheMotors) {
  SessionOptions other;
  other.host_schema_hash = protocol::kSchemaHash ^ 0x5a5a5a5au;
  auto head = connect_unhomed(other);
  EXPECT_FALSE(head->session().schema_matches());
  EXPECT_THROW(head->enable(), CommandRefused);  // the host refuses first
  protocol::Enable e;
  e.axis_mask = protocol::kAllAxesMask;
  try {
    head->session().command(e);  // and the firmware refuses too
    FAIL() << "the firmware enabled the motors for another schema";
  } catch (const CommandRefused& r) {
    EXPECT_EQ(r.reason(), protocol::NakReason::schema_mismatch);
  }
  // Nor anything else but identify, ping, stats and stopping (issue 11, item 5).
  protocol::TelemetryRequest telemetry;
  telemetry.rate_hz = 100;
  EXPECT_THROW(head->session().command(telemetry), CommandRefused);
  EXPECT_NO_THROW(head->session().request_stats());
  EXPECT_THROW(head->status(), CommandRefused);  // no telemetry for it, and it says why
  head.reset();
  auto matching = connect_unhomed();
  for (const auto& a : matching->status().axes) EXPECT_EQ(a.state, protocol::AxisState::disabled);
}

TEST_P(HeadDevice, KeepalivesKeepTheClockSyncFedSoTelemetryTimesStayTrue) {
  auto head = connect();
  // A ping every 100 ms, each a clock-sync sample (only the handshake's few once did): 10
  // within 1.5 s, or a few more where a starved emulator answers late (each ping waits for
  // the last one's answer).
  EXPECT_TRUE(eventually([&] { return head->session().clock().samples() >= 10u; }, 5s))
      << head->session().clock().samples() << " clock-sync samples";
  // Each frame's MCU stamp, on the host clock, falls before its arrival: the session bounds
  // its mapping by every frame (CI's busy machine once saw frames mapped 3-5 ms after they
  // were read, the mapping fitted to replies held up on their way back). And the quickest
  // arrivals come just after their stamps (a mapping pushed early would put all of them
  // late), unless the board skipped time meanwhile: a starved emulator's clock lags real
  // time by up to its catch-up, and its frames are then late by the lag. Only the lower
  // end is bounded for each frame: a busy machine may hold any one back for tens of ms.
  const BoardClockReading before = read_board_clock(*head);
  head->start_recording();
  std::this_thread::sleep_for(300ms);
  const auto samples = head->stop_recording();
  const double skipped = skipped_ms(*head, before);
  ASSERT_GT(samples.size(), 100u);
  double quickest_ms = 1e9;
  for (const auto& s : samples) {
    const double latency_ms = (s.received_host_us - s.host_time_us) / 1e3;
    EXPECT_GE(latency_ms, -0.01);
    quickest_ms = std::min(quickest_ms, latency_ms);
  }
  if (skipped <= kSkippedTolerance_ms) {
    EXPECT_LT(quickest_ms, 10.0);
  } else {
    std::printf("the board skipped %.1f ms; the quickest frame came %.1f ms after its stamp\n", skipped, quickest_ms);
  }
}

TEST_P(HeadDevice, AHostThatFallsBehindGetsLinkBehindNotAGazeFigure) {
  // Every FLANGE pose takes 150 ms to come (as if the arm's controller answered that
  // late), so each target reaches the firmware 150 ms after its instant: past the
  // pursuit timeout. The firmware refuses them (it once chased them to the soft limits);
  // hold_gaze says so by name instead of returning a gaze that was never held.
  auto head = connect();
  head->enable();
  const RobotConfig robot;  // the PUMA at INIT, as the main job's session
  SwayMotion sway;
  sway.centre = robot.flange_in_lab();
  sway.peak_speed_mm_s = 50;
  sway.peak_rate_rad_s = 0.1;
  const device::FlangeMotion slow = [&](double t_s) {
    if (t_s > 0) std::this_thread::sleep_for(150ms);
    return sway.at(t_s);
  };
  const Point<Lab> point(Eigen::Vector3d(650, 1500, 975));
  const uint32_t before = head->session().fault_tally(protocol::FaultCode::target_late).count;
  try {
    hold_gaze(*head, robot.head().geometry(), point, slow, 0.5);
    FAIL() << "targets 150 ms late must not pass as a held gaze";
  } catch (const LinkBehind& e) {
    EXPECT_NE(std::string(e.what()).find("ms behind"), std::string::npos) << e.what();
  }
  const auto late = head->session().fault_tally(protocol::FaultCode::target_late);
  EXPECT_GT(late.count, before);
  EXPECT_GT(late.last_detail, 100000);  // us late, as the firmware saw it
  // And the head was never sent chasing them: it is where the first target put it.
  for (const auto& a : head->status().axes) EXPECT_NE(a.state, protocol::AxisState::fault);
}

TEST_P(HeadDevice, MovingAnEStoppedOrDisabledHeadIsADeviceFaultNamingEachAxis) {
  auto head = connect();
  head->enable();
  head->estop();
  try {
    head->move_to({5, 0, 0});
    FAIL() << "an e-stopped head took a move";
  } catch (const DeviceFault& e) {
    EXPECT_NE(std::string(e.what()).find("e-stopped"), std::string::npos) << e.what();
    for (const auto& a : e.axes()) EXPECT_EQ(a.state, protocol::AxisState::estop);
    // An e-stop names no axis: it is the head's code.
    EXPECT_NE(std::find(e.codes().begin(), e.codes().end(), protocol::FaultCode::estop), e.codes().end()) << e.what();
  }
  // Enabling clears it; a disabled axis then is a fault to wait on, not a bare Error.
  head->enable();
  head->disable(1);
  head->move_to({5, 0, 0});
  try {
    head->wait_settled(0.05, 1s);
    FAIL() << "a disabled axis settled";
  } catch (const DeviceFault& e) {
    EXPECT_NE(std::string(e.what()).find("alt is disabled"), std::string::npos) << e.what();
    EXPECT_EQ(e.axes()[0].state, protocol::AxisState::disabled);
    EXPECT_TRUE(e.axes()[0].codes.empty()) << e.what();  // the e-stop before the enable is history
  }
}

// An e-stop mid-saccade returns once every axis is in its e-stop, still braking; an
// enable then waits for the axes to come to rest instead of failing not_at_rest (CI saw
// that refusal on a busy machine).
TEST_P(HeadDevice, EnableRightAfterAnEStopMidSaccadeWaitsForRestThenHolds) {
  auto head = connect();
  head->enable();
  for (int trial = 0; trial < 3; ++trial) {
    head->move_to({trial % 2 ? -30.0 : 30.0, 0, 0});
    std::this_thread::sleep_for(60ms);  // under way
    head->estop();
    const HeadStatus st = head->enable();
    for (const auto& a : st.axes) EXPECT_EQ(a.state, protocol::AxisState::holding) << a.name << " trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(SimAndQemu, HeadDevice, testing::Values(DeviceProcess::Kind::sim, DeviceProcess::Kind::qemu),
                         device_name);

TEST(HeadSim, AStuckEncoderFaultsAndTheMotorsGoOff) {
  // Absolute encoders (no homing): the encoder freezes from the first tick, before any homing could.
  DeviceProcess sim(DeviceProcess::Kind::sim, {"--freeze-encoder", "0", "--after-ms", "0", "--absolute"});
  auto head = HeadClient::open(sim.port(), 1000);
  head->enable();
  head->move_to({20, 0, 0});
  try {
    head->wait_settled(0.05, 2s);
    FAIL() << "a frozen encoder must fault";
  } catch (const DeviceFault& e) {
    EXPECT_NE(std::string(e.what()).find("encoder"), std::string::npos) << e.what();
    // The code on the axis that reported it (alt's encoder was frozen), and on the head.
    const auto& alt = e.axes()[0].codes;
    EXPECT_NE(std::find(alt.begin(), alt.end(), protocol::FaultCode::encoder), alt.end()) << e.what();
    EXPECT_NE(std::find(e.codes().begin(), e.codes().end(), protocol::FaultCode::encoder), e.codes().end());
    for (const auto& a : e.axes()) EXPECT_EQ(a.state, protocol::AxisState::fault);
  }
  const HeadStatus st = head->status();
  for (const auto& a : st.axes) {
    EXPECT_EQ(a.state, protocol::AxisState::fault);
    EXPECT_EQ(a.effort_percent, 0);
  }
  ASSERT_FALSE(st.faults.empty());
  EXPECT_EQ(st.faults[0], "encoder");
}

TEST(HeadSim, PursuitOfA30DegPerSecondSinusoidOverThePty) {
  DeviceProcess sim(DeviceProcess::Kind::sim);
  auto head = HeadClient::open(sim.port(), 1000);
  head->home();
  const double t0 = static_cast<double>(head->session().host_time_us()) + 5000.0;
  const double w = 2 * kPi * 0.5, amplitude = 30.0 / w;
  head->start_recording();
  auto next = std::chrono::steady_clock::now();
  while (static_cast<double>(head->session().host_time_us()) < t0 + 2.5e6) {
    const double at = std::max(static_cast<double>(head->session().host_time_us()), t0);
    head->track({0, amplitude * std::sin(w * (at - t0) * 1e-6), 0}, {0, 30.0 * std::cos(w * (at - t0) * 1e-6), 0}, at);
    next += 5ms;
    std::this_thread::sleep_until(next);
  }
  const auto samples = head->stop_recording();
  double sum = 0;
  int n = 0;
  for (const auto& s : samples) {
    if (s.host_time_us < t0 + 0.5e6 || s.host_time_us > t0 + 2.5e6) continue;
    const double e = deg_of_steps(s.telemetry.position[1]) - amplitude * std::sin(w * (s.host_time_us - t0) * 1e-6);
    sum += e * e;
    ++n;
  }
  ASSERT_GT(n, 1000);
  EXPECT_LE(std::sqrt(sum / n), 0.05);
}

}  // namespace
}  // namespace headkit::device
