// SPDX-License-Identifier: MIT
// The Supervisor alone, with no board, no endpoint and no motion: fed observations of an
// axis (a rigid body under the torque the loop asked for, in this file), it must find each
// fault at the time docs/servo.md states, never on a healthy axis, decide the stop the
// table gives it, latch what latches, and run the watchdog and the e-stop input as stated.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "headkit/firmware/angle_steps.hpp"
#include "headkit/firmware/supervisor.hpp"
#include "seeded_rng.hpp"

namespace headkit::firmware {
namespace {

using protocol::fault_bit;

constexpr float kDeg = kPi_f / 180.0f;

HeadConfig head() { return default_head_config("supervisor-test"); }

uint32_t ticks_of_ms(const HeadConfig& h, uint32_t ms) { return ms * h.loop_rate_hz / 1000u; }

// An axis as the supervisor sees it: a rigid body at the joint turning under the torque
// the loop asks for, delivered in full or in part (a weak drive), its encoder moving with
// it or frozen. `reference_rad` is where its loop was asked to be.
class ObservedAxis {
 public:
  ObservedAxis(const HeadConfig& h, int axis)
      : model_(h.axes[axis].model), dt_s_(1.0f / static_cast<float>(h.loop_rate_hz)) {
    seen_.counts = 0;
    seen_.position_rad = 0;
    seen_.velocity_rad_s = 0;
    seen_.reference_rad = 0;
    seen_.torque_Nm = 0;
    seen_.reach = h.axes[axis].soft;
  }
  float delivered_share = 1.0f;
  bool encoder_frozen = false;

  // One tick under `torque_Nm`; the reference `error_rad` ahead of the axis.
  const AxisObservation& step(float torque_Nm, float error_rad = 0) {
    const float v = seen_.velocity_rad_s;
    const float friction = model_.coulomb_friction_Nm * (v > 0 ? 1.0f : (v < 0 ? -1.0f : (torque_Nm < 0 ? -1.f : 1.f)));
    const float net = delivered_share * torque_Nm - friction - model_.viscous_friction_Nms * v;
    seen_.velocity_rad_s = v + net / model_.inertia_kgm2 * dt_s_;
    seen_.position_rad += seen_.velocity_rad_s * dt_s_;
    if (!encoder_frozen) ++seen_.counts;  // turning: a count or more a tick at these torques
    seen_.torque_Nm = torque_Nm;
    seen_.reference_rad = seen_.position_rad + error_rad;
    return seen_;
  }
  AxisObservation& seen() { return seen_; }
  const AxisModel& model() const { return model_; }

 private:
  AxisModel model_;
  float dt_s_;
  AxisObservation seen_;
};

// A supervisor watching one axis of the shipped head from boot, as the controller builds
// it (configured, then armed at the axis's counts), and the axis it watches.
struct Watch {
  explicit Watch(int watched_axis, uint32_t boot_us = 0) : axis(watched_axis), a(h, watched_axis) {
    s.configure(h, boot_us);
    s.rearm_axis(axis, a.seen().counts);
  }
  // Ticks until check_axis decides something, or -1 within `max_ticks`.
  template <class Step>
  int ticks_to_fault(int max_ticks, Step step, Decision* found = nullptr) {
    for (int i = 1; i <= max_ticks; ++i) {
      const Decision d = s.check_axis(axis, step());
      if (d.report || d.response != Response::none) {
        if (found) *found = d;
        return i;
      }
    }
    return -1;
  }
  int stall_ticks() const { return static_cast<int>(ticks_of_ms(h, h.stall_ms)); }
  float beyond_stall_rad() const { return h.stall_error_rad + 0.1f * kDeg; }

  HeadConfig h = head();
  int axis;
  Supervisor s;
  ObservedAxis a;
};

TEST(SupervisorAlone, EachFaultGetsTheStopThatDocsServoTableGivesIt) {
  EXPECT_EQ(response_to(FaultCode::watchdog), Response::stop_moving_then_hold);
  EXPECT_EQ(response_to(FaultCode::estop), Response::stop_all_then_estop);
  for (FaultCode c : {FaultCode::encoder, FaultCode::stall, FaultCode::position_limit, FaultCode::oscillation,
                      FaultCode::overspeed, FaultCode::home_switch_missing, FaultCode::unexpected_stop,
                      FaultCode::index_missing, FaultCode::homing_timeout}) {
    EXPECT_EQ(response_to(c), Response::brake_axis_stop_others) << protocol::fault_name(static_cast<uint8_t>(c));
  }
  for (FaultCode c : {FaultCode::target_rejected, FaultCode::target_late, FaultCode::overrun, FaultCode::target_unhomed,
                      FaultCode::geometry_mismatch}) {
    EXPECT_EQ(response_to(c), Response::none) << protocol::fault_name(static_cast<uint8_t>(c));
  }
  // What an enable clears: every fault whose stop ends braked, and nothing else.
  EXPECT_EQ(latched_fault_mask(),
            fault_bit(FaultCode::encoder) | fault_bit(FaultCode::stall) | fault_bit(FaultCode::position_limit) |
                fault_bit(FaultCode::estop) | fault_bit(FaultCode::oscillation) | fault_bit(FaultCode::overspeed) |
                fault_bit(FaultCode::home_switch_missing) | fault_bit(FaultCode::unexpected_stop) |
                fault_bit(FaultCode::index_missing) | fault_bit(FaultCode::homing_timeout));
}

TEST(SupervisorAlone, AHealthyAxisUnderAnyTorqueRaisesNothing) {
  auto rng = test::make_rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    Watch w(trial % kAxisCount);
    w.a.seen().reach = {-1e9f, 1e9f};  // the limit check is its own test
    const float peak = w.a.model().max_torque_Nm();
    // Random pushes, each held a random while, both ways, with a small following error;
    // the speed kept under the overspeed bound by pushing back when near it.
    const float speed_bound = w.h.axes[w.axis].motion.max_velocity;
    float torque = 0;
    int hold_ticks = 0;
    for (int i = 0; i < 3000; ++i) {
      if (hold_ticks-- == 0) {
        torque = static_cast<float>(test::uniform(rng, -peak, peak));
        hold_ticks = std::uniform_int_distribution<int>(20, 400)(rng);
      }
      const float v = w.a.seen().velocity_rad_s;
      if (std::abs(v) > 0.8f * speed_bound) torque = -std::copysign(peak, v);
      const float error = static_cast<float>(test::uniform(rng, -0.1, 0.1)) * kDeg;
      const Decision d = w.s.check_axis(w.axis, w.a.step(torque, error));
      ASSERT_FALSE(d.report) << "trial " << trial << " tick " << i << ": "
                             << protocol::fault_name(static_cast<uint8_t>(d.code));
    }
  }
}

TEST(SupervisorAlone, FrozenCountsWhilePushingHardAreAnEncoderFaultAfterTheStuckTime) {
  for (int axis = 0; axis < kAxisCount; ++axis) {
    Watch w(axis);
    w.a.encoder_frozen = true;
    w.a.seen().counts = 1234;
    w.s.rearm_axis(axis, 1234);  // as at boot and at an enable: the counts it starts from
    const float hard = 0.6f * w.a.model().max_torque_Nm();
    Decision d;
    EXPECT_EQ(w.ticks_to_fault(
                  10000, [&] { return w.a.step(hard); }, &d),
              static_cast<int>(ticks_of_ms(w.h, w.h.encoder_stuck_ms)));
    EXPECT_EQ(d.code, FaultCode::encoder);
    EXPECT_EQ(d.axis, axis);
    EXPECT_EQ(d.detail, 1234);  // the counts it froze at
    EXPECT_EQ(d.response, Response::brake_axis_stop_others);
    EXPECT_TRUE(w.s.faults() & fault_bit(FaultCode::encoder));
  }
}

TEST(SupervisorAlone, FrozenCountsAtThreeTimesFrictionTakeTenTimesTheStuckTime) {
  Watch w(1), quiet(1);
  const int factor_ticks = static_cast<int>(Supervisor::kEncoderStuckFrictionFactor *
                                            ticks_of_ms(w.h, w.h.encoder_stuck_ms));
  for (Watch* x : {&w, &quiet}) {
    x->a.encoder_frozen = true;
    x->a.seen().reach = {-1e9f, 1e9f};
  }
  const float friction = w.a.model().coulomb_friction_Nm;
  ASSERT_LT(3.5f * friction, 0.5f * w.a.model().max_torque_Nm());
  Decision d;
  EXPECT_EQ(w.ticks_to_fault(
                100000, [&] { return w.a.step(3.5f * friction); }, &d),
            factor_ticks);
  EXPECT_EQ(d.code, FaultCode::encoder);
  // Under 3x friction frozen counts read as a perfect hold: nothing (docs/servo.md says so).
  EXPECT_EQ(quiet.ticks_to_fault(4 * factor_ticks, [&] { return quiet.a.step(2.5f * friction); }), -1);
}

TEST(SupervisorAlone, ADriveDeliveringUnderFortyPercentOfTheModelsSpeedChangeIsAStall) {
  auto rng = test::make_rng(2);
  for (int trial = 0; trial < 300; ++trial) {
    Watch w(trial % kAxisCount);
    const float peak = w.a.model().max_torque_Nm();
    const float torque = static_cast<float>(test::uniform(rng, 0.5, 1.0)) * peak * (trial % 2 ? -1.0f : 1.0f);
    w.a.delivered_share = static_cast<float>(test::uniform(rng, 0.0, 0.37));
    Decision d;
    ASSERT_EQ(w.ticks_to_fault(
                  1000, [&] { return w.a.step(torque); }, &d),
              static_cast<int>(Supervisor::kDriveCheckTicks))
        << "trial " << trial << " share " << w.a.delivered_share;
    EXPECT_EQ(d.code, FaultCode::stall);
    EXPECT_EQ(d.response, Response::brake_axis_stop_others);
    // The detail: the speed change the model expected over the window, in mrad/s (the
    // friction's sign follows the barely moving axis's, so within a friction's worth).
    const double window_s = static_cast<double>(Supervisor::kDriveCheckTicks) / w.h.loop_rate_hz;
    const double asked_dv = torque / w.a.model().inertia_kgm2 * window_s;
    EXPECT_NEAR(d.detail * 1e-3, asked_dv, 0.15 * std::abs(asked_dv));
  }
  for (int trial = 0; trial < 300; ++trial) {
    Watch w(trial % kAxisCount);
    const float torque = static_cast<float>(test::uniform(rng, 0.5, 1.0)) * w.a.model().max_torque_Nm();
    // At least 40 % of the change, friction included (friction is up to a tenth of half
    // the peak torque here, so a share of 0.55 or more).
    w.a.delivered_share = static_cast<float>(test::uniform(rng, 0.55, 1.5));
    // Four windows, through zero speed so as to stay inside the overspeed bound.
    const int ticks = 4 * static_cast<int>(Supervisor::kDriveCheckTicks);
    const float windows_s = static_cast<float>(ticks) / static_cast<float>(w.h.loop_rate_hz);
    w.a.seen().velocity_rad_s = -0.5f * w.a.delivered_share * torque / w.a.model().inertia_kgm2 * windows_s;
    ASSERT_EQ(w.ticks_to_fault(ticks, [&] { return w.a.step(torque); }), -1)
        << "trial " << trial << " share " << w.a.delivered_share;
  }
}

TEST(SupervisorAlone, AFollowingErrorBeyondTheStallBoundForTheStallTimeIsAStall) {
  Watch w(0);
  const float error = w.beyond_stall_rad();
  // Beyond the bound for one tick less than the stall time, then back: nothing, and the
  // count starts again.
  EXPECT_EQ(w.ticks_to_fault(w.stall_ticks() - 1, [&] { return w.a.step(0, error); }), -1);
  EXPECT_EQ(w.ticks_to_fault(1, [&] { return w.a.step(0, 0); }), -1);
  Decision d;
  EXPECT_EQ(w.ticks_to_fault(
                10 * w.stall_ticks(), [&] { return w.a.step(0, -error); }, &d),
            w.stall_ticks());
  EXPECT_EQ(d.code, FaultCode::stall);
  EXPECT_EQ(d.detail, steps_of(-error));
}

TEST(SupervisorAlone, TheFollowingErrorSwingingAcrossItsBandIsAnOscillation) {
  Watch w(2);
  const float swing = 2.0f * w.h.oscillation_error_rad;
  int tick = 0;
  Decision d;
  // Across the band every 2.5 ms (200 Hz): the eighth crossing is the fault.
  const int found = w.ticks_to_fault(
      100000, [&] { return w.a.step(0, ((tick++ / 25) % 2 ? -swing : swing)); }, &d);
  EXPECT_EQ(found, 25 * static_cast<int>(w.h.oscillation_half_cycles) + 1);
  EXPECT_EQ(d.code, FaultCode::oscillation);
}

TEST(SupervisorAlone, AMeasuredSpeedBeyondTheOverspeedRatioIsARunaway) {
  for (int axis = 0; axis < kAxisCount; ++axis) {
    for (const float sign : {1.0f, -1.0f}) {
      Watch w(axis);
      const float bound = w.h.overspeed_ratio * w.h.axes[axis].motion.max_velocity;
      w.a.seen().reach = {-1e9f, 1e9f};
      w.a.seen().velocity_rad_s = sign * 0.99f * bound;
      EXPECT_EQ(w.ticks_to_fault(1, [&] { return w.a.step(0); }), -1);
      w.a.seen().velocity_rad_s = sign * 1.01f * bound;
      Decision d;
      EXPECT_EQ(w.ticks_to_fault(
                    1, [&] { return w.a.step(0); }, &d),
                1);
      EXPECT_EQ(d.code, FaultCode::overspeed);
      EXPECT_EQ(d.detail > 0, sign > 0);
    }
  }
}

TEST(SupervisorAlone, AMeasuredPositionBeyondTheReachByTheMarginIsAPositionLimitFault) {
  const HeadConfig h = head();
  auto rng = test::make_rng(3);
  for (int trial = 0; trial < 500; ++trial) {
    Supervisor s;
    s.configure(h, 0);
    AxisObservation o;
    o.counts = trial;
    o.velocity_rad_s = 0;
    o.torque_Nm = 0;
    const float lo = static_cast<float>(test::uniform(rng, -60, 0)) * kDeg;
    const float hi = static_cast<float>(test::uniform(rng, 0, 60)) * kDeg;
    o.reach = {lo, hi};
    const float beyond = static_cast<float>(test::uniform(rng, 0.01, 10)) * kDeg;
    const bool high = trial % 2 == 0;
    // Inside the margin: nothing.
    o.position_rad = high ? hi + h.limit_margin_rad - 0.005f * kDeg : lo - h.limit_margin_rad + 0.005f * kDeg;
    o.reference_rad = o.position_rad;
    ASSERT_FALSE(s.check_axis(0, o).report) << trial;
    o.position_rad = high ? hi + h.limit_margin_rad + beyond : lo - h.limit_margin_rad - beyond;
    o.reference_rad = o.position_rad;
    const Decision d = s.check_axis(0, o);
    ASSERT_TRUE(d.report) << trial;
    EXPECT_EQ(d.code, FaultCode::position_limit);
    EXPECT_EQ(d.detail, steps_of(o.position_rad));
  }
}

TEST(SupervisorAlone, TheWatchdogFiresOnceWhileAnAxisMovesAndClearsWhenTheHostIsHeard) {
  const HeadConfig h = head();
  Supervisor s;
  const uint32_t t0 = 4294800000u;  // the clock wraps 0.17 s later
  s.configure(h, t0);
  const uint32_t limit_us = h.watchdog_ms * 1000u;
  EXPECT_FALSE(s.watchdog(false, t0 + 10 * limit_us).report);  // nothing moves: never
  EXPECT_FALSE(s.watchdog(true, t0 + limit_us).report);
  const Decision d = s.watchdog(true, t0 + limit_us + 1);
  EXPECT_TRUE(d.report);
  EXPECT_EQ(d.code, FaultCode::watchdog);
  EXPECT_EQ(d.axis, kAxisCount);
  EXPECT_EQ(d.detail, static_cast<int32_t>(limit_us + 1));
  EXPECT_EQ(d.response, Response::stop_moving_then_hold);
  EXPECT_EQ(s.faults(), fault_bit(FaultCode::watchdog));
  EXPECT_FALSE(s.watchdog(true, t0 + 2 * limit_us).report);  // once
  s.heard_from_host(0, t0 + 2 * limit_us);                   // no new frame: still silent
  EXPECT_EQ(s.faults(), fault_bit(FaultCode::watchdog));
  s.heard_from_host(1, t0 + 2 * limit_us);
  EXPECT_EQ(s.faults(), 0);
  EXPECT_FALSE(s.watchdog(true, t0 + 3 * limit_us).report);
  EXPECT_TRUE(s.watchdog(true, t0 + 3 * limit_us + 1).report);  // armed again
  // An enable restarts it; an enable does not clear its bit (only the host being heard).
  s.restart_watchdog(t0 + 5 * limit_us);
  EXPECT_EQ(s.faults(), fault_bit(FaultCode::watchdog));
  s.clear_latched();
  EXPECT_EQ(s.faults(), fault_bit(FaultCode::watchdog));
}

TEST(SupervisorAlone, TheEStopInputStopsEveryTickWhileAssertedAndIsReportedOnItsEdgeOnly) {
  Supervisor s;
  s.configure(head(), 0);
  EXPECT_EQ(s.estop_input(false).response, Response::none);
  for (int press = 0; press < 3; ++press) {
    const Decision edge = s.estop_input(true);
    EXPECT_TRUE(edge.report);
    EXPECT_EQ(edge.code, FaultCode::estop);
    EXPECT_EQ(edge.detail, Supervisor::kEstopInputReason);
    EXPECT_EQ(edge.response, Response::stop_all_then_estop);
    for (int tick = 0; tick < 5; ++tick) {
      const Decision held = s.estop_input(true);
      EXPECT_FALSE(held.report);
      EXPECT_EQ(held.response, Response::stop_all_then_estop);  // level-triggered
    }
    EXPECT_EQ(s.estop_input(false).response, Response::none);
    EXPECT_TRUE(s.faults() & fault_bit(FaultCode::estop));  // latched past the release
    s.clear_latched();
    EXPECT_EQ(s.faults(), 0);
  }
  const Decision command = s.estop_command(-7);
  EXPECT_TRUE(command.report);
  EXPECT_EQ(command.detail, -7);
  EXPECT_EQ(command.response, Response::stop_all_then_estop);
}

TEST(SupervisorAlone, RearmingAnAxisStartsItsChecksAfresh) {
  Watch w(0);
  const float error = w.beyond_stall_rad();
  EXPECT_EQ(w.ticks_to_fault(w.stall_ticks() - 1, [&] { return w.a.step(0, error); }), -1);
  w.s.rearm_axis(0, w.a.seen().counts);
  EXPECT_EQ(w.ticks_to_fault(10 * w.stall_ticks(), [&] { return w.a.step(0, error); }), w.stall_ticks());
  // The other axes' checks are their own.
  for (int i = 0; i < w.stall_ticks() - 1; ++i) ASSERT_FALSE(w.s.check_axis(1, w.a.step(0, error)).report);
}

}  // namespace
}  // namespace headkit::firmware
