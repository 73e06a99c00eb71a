// SPDX-License-Identifier: MIT
// The supervisor (docs/servo.md, "The supervisor" and "Stops"): the host watchdog, the
// e-stop (input and command), each axis's fault checks (encoder frozen while pushing, a
// drive weaker than asked, stall, oscillation, overspeed, position limit), the latching of
// faults, and which stop each fault gets. It decides and does nothing itself: it is fed
// what was observed (frames from the host, the e-stop input, each axis's measurement,
// reference and torque) and returns a Decision, which the controller carries out on the
// axes (the stop) and on the wire (the FaultReport). It knows no board, no endpoint and no
// axis's motion, so it is tested alone (tests/firmware/test_supervisor_checks.cpp).
// Called from the control tick (heard_from_host, estop_input, watchdog, check_axis) and
// from the protocol handlers (estop_command, restart_watchdog, rearm_axis, clear_latched),
// never both at once; nothing blocks or allocates.
#pragma once

#include <stdint.h>

#include "headkit/firmware/axis_model.hpp"
#include "headkit/firmware/head_config.hpp"
#include "headkit/firmware/oscillation_monitor.hpp"
#include "headkit/protocol/head_state.hpp"

namespace headkit::firmware {

using protocol::FaultCode;

// The stop a fault calls for (docs/servo.md's table of stops).
enum class Response : uint8_t {
  none,                   // reported only (a refused target), or nothing found
  stop_moving_then_hold,  // the axes following a saccade or stream: a controlled stop, then hold
  stop_all_then_estop,    // every axis: a controlled stop, then braked; latched
  brake_axis_stop_others  // the axis concerned braked at once; every other stopped, then braked; latched
};

constexpr Response response_to(FaultCode code) {
  switch (code) {
    case FaultCode::watchdog: return Response::stop_moving_then_hold;
    case FaultCode::estop: return Response::stop_all_then_estop;
    case FaultCode::encoder:
    case FaultCode::stall:
    case FaultCode::position_limit:
    case FaultCode::oscillation:
    case FaultCode::overspeed:
    // Homing that failed: its axis is braked where it is (its position is unknown), the
    // others brought to rest, so a person looks before anything moves again.
    case FaultCode::home_switch_missing:
    case FaultCode::unexpected_stop:
    case FaultCode::index_missing:
    case FaultCode::homing_timeout: return Response::brake_axis_stop_others;
    case FaultCode::target_unhomed:
    case FaultCode::geometry_mismatch:
    case FaultCode::target_rejected:
    case FaultCode::target_late:
    case FaultCode::overrun: return Response::none;
  }
  return Response::none;
}

// Latched until an enable clears it: the faults whose stop ends braked.
constexpr bool latches(FaultCode code) {
  const Response r = response_to(code);
  return r == Response::stop_all_then_estop || r == Response::brake_axis_stop_others;
}

constexpr uint16_t latched_fault_mask() {
  uint16_t mask = 0;
  for (int c = 0; c < protocol::kFaultCodeCount; ++c) {
    if (latches(static_cast<FaultCode>(c))) mask = static_cast<uint16_t>(mask | fault_bit(static_cast<FaultCode>(c)));
  }
  return mask;
}

// What the supervisor decided. `code`, `axis` and `detail` mean something only when
// `report` is set or `response` is not none.
struct Decision {
  Response response = Response::none;
  bool report = false;  // a FaultReport (code, axis, detail) to send
  FaultCode code = FaultCode::encoder;
  int axis = 0;  // kAxisCount: the head as a whole
  int32_t detail = 0;
};

// One axis as the tick left it, after its loop ran.
struct AxisObservation {
  int32_t counts;        // the encoder's, this tick
  float position_rad;    // the observer's
  float velocity_rad_s;  // the observer's
  float reference_rad;   // where the loop was asked to be
  float torque_Nm;       // what the loop asked for, after the current limit
  SoftLimits reach;      // the bound the axis is held to (AxisMotion::reach)
};

class Supervisor {
 public:
  // The head's thresholds and each axis's model; the host counts as heard at now_us.
  void configure(const HeadConfig& head, uint32_t now_us);

  // Each tick: any frame from the host, good or not a command, proves it is there (the
  // watchdog restarts, and its fault clears).
  // (The three per-tick calls are inline: the M4's tick budget.)
  void heard_from_host(uint32_t frames_received, uint32_t now_us) {
    if (frames_received == last_host_frames_) return;
    last_host_frames_ = frames_received;
    last_host_us_ = now_us;
    if (watchdog_fired_) {
      watchdog_fired_ = false;
      faults_ &= static_cast<uint16_t>(~fault_bit(FaultCode::watchdog));
    }
  }
  // An enable restarts the watchdog.
  void restart_watchdog(uint32_t now_us) { last_host_us_ = now_us; }
  // Each tick: the host silent longer than the watchdog while an axis moves (once, until
  // the host is heard again).
  Decision watchdog(bool any_axis_in_motion, uint32_t now_us) {
    if (!any_axis_in_motion || now_us - last_host_us_ <= watchdog_ms_ * 1000u || watchdog_fired_) return Decision{};
    watchdog_fired_ = true;
    return found(FaultCode::watchdog, kAxisCount, static_cast<int32_t>(now_us - last_host_us_));
  }
  // Each tick, level-triggered: while asserted every axis goes to (or stays in) the
  // e-stop, whatever was enabled since; latched and reported on the edge only.
  Decision estop_input(bool asserted) {
    Decision d;
    if (asserted && !estop_input_was_) {
      d = found(FaultCode::estop, kAxisCount, kEstopInputReason);
    } else if (asserted) {
      d.response = response_to(FaultCode::estop);  // the stop again, reported once already
    }
    estop_input_was_ = asserted;
    return d;
  }
  Decision estop_command(int32_t reason);
  // Homing of `axis` failed (axis_homing.hpp): latched like the axis checks' faults.
  Decision homing_failed(FaultCode code, int axis, int32_t detail) { return found(code, axis, detail); }
  // Each tick, for an axis whose loop ran: the first of its checks that fails.
  Decision check_axis(int axis, const AxisObservation& seen);

  // The axis took hold from rest (an enable): its checks start afresh from these counts.
  void rearm_axis(int axis, int32_t counts);
  // An enable with no axis left latched: the latched faults clear (not the watchdog's).
  void clear_latched() { faults_ &= static_cast<uint16_t>(~latched_fault_mask()); }
  // Held faults, one bit each (Telemetry::faults): latched ones and the watchdog's.
  uint16_t faults() const { return faults_; }

  static constexpr int32_t kEstopInputReason = 1;  // FaultReport::detail for the input
  // Frozen counts while pushing at 3x friction (not hard) are a fault after this many
  // times encoder_stuck_ms.
  static constexpr uint32_t kEncoderStuckFrictionFactor = 10;
  static constexpr uint32_t kDriveCheckTicks = 50;  // 5 ms at 10 kHz
  static constexpr float kDriveDeliveredShare = 0.4f;

 private:
  struct AxisWatch {
    AxisModel model;
    float board_speed_rad_s;  // the board's saccade speed
    int32_t stuck_counts;
    uint32_t stuck_ticks, stuck_hard_ticks, stall_ticks;
    // The drive check: over a window of hard pushing one way, the speed change the model
    // expects against what the observer saw.
    uint32_t drive_ticks;
    float drive_direction, drive_start_velocity, drive_expected_dv;
    OscillationMonitor oscillation;
  };
  bool drive_weaker_than_asked(AxisWatch& w, const AxisObservation& seen) const;
  // Holds `code` (Telemetry::faults) and decides its stop and its report.
  Decision found(FaultCode code, int axis, int32_t detail);

  AxisWatch axes_[kAxisCount] = {};
  float dt_s_ = 0;
  uint32_t loop_rate_hz_ = 0;
  uint32_t watchdog_ms_ = 0;
  uint32_t encoder_stuck_ticks_ = 0;
  float stall_error_rad_ = 0;
  uint32_t stall_ms_ = 0;
  float overspeed_ratio_ = 0;
  float limit_margin_rad_ = 0;

  uint16_t faults_ = 0;  // latched until an enable clears them; the watchdog's until the host is heard
  uint32_t last_host_frames_ = 0, last_host_us_ = 0;
  bool watchdog_fired_ = false;
  bool estop_input_was_ = false;
};

}  // namespace headkit::firmware
