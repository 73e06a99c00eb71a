// SPDX-License-Identifier: MIT
// The control core: three axes under one supervisor, served over the protocol. A board
// feeds it received bytes (on_byte) and calls tick() at the loop rate; it reads the
// encoders and drives the bridges through Board. Per tick and axis: the encoder observer,
// the reference (saccade trajectory, pursuit of a streamed target, or hold), the cascaded
// loop, the fault checks. The supervisor never plans or follows a reference beyond a soft
// limit (pursuit brakes ahead of one), and every stop reaches rest (docs/servo.md, "Stops"):
//   controlled stop (IEC 60204-1 category 2): the watchdog, a pursuit stream that ends:
//     decelerate at the board's saccade acceleration, then hold;
//   disable: the same deceleration, then the bridge off;
//   e-stop (input or command), and any fault on another axis (category 1): the same
//     deceleration, then the winding shorted (Bridge::brake) and latched;
//   an axis whose loop cannot be trusted (encoder, stall, limit breach, oscillation,
//     overspeed): braked at once with the winding shorted; the others stop as above.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "headkit/firmware/axis_controller.hpp"
#include "headkit/firmware/board.hpp"
#include "headkit/firmware/encoder_observer.hpp"
#include "headkit/firmware/gain_bounds.hpp"
#include "headkit/firmware/head_config.hpp"
#include "headkit/firmware/oscillation_monitor.hpp"
#include "headkit/firmware/trajectory.hpp"
#include "headkit/protocol/firmware_endpoint.hpp"
#include "headkit/protocol/head_state.hpp"

namespace headkit::firmware {

using protocol::AxisState;
using protocol::FaultCode;
using protocol::NakReason;

class HeadController {
 public:
  HeadController(Board& board, const HeadConfig& config);
  HeadController(const HeadController&) = delete;
  HeadController& operator=(const HeadController&) = delete;

  void on_byte(uint8_t byte) { endpoint_.on_byte(byte, board_.now_us()); }
  // One control period. Call at config.loop_rate_hz.
  void tick();

  // For boards and tests.
  AxisState state(int axis) const { return axes_[axis].state; }
  float position_rad(int axis) const { return axes_[axis].observer.position(); }
  float velocity_rad_s(int axis) const { return axes_[axis].observer.velocity(); }
  const Reference& reference(int axis) const { return axes_[axis].ref; }
  float torque_Nm(int axis) const { return axes_[axis].output.torque_Nm; }
  uint16_t faults() const { return faults_; }
  const HeadConfig& config() const { return config_; }
  const AxisConfig& axis_config(int axis) const { return axes_[axis].config; }
  float period_s() const { return dt_s_; }
  uint32_t ticks() const { return tick_count_; }
  // Telemetry frames not sent because the serial port was still busy with earlier bytes.
  uint32_t telemetry_deferred() const { return telemetry_deferred_; }

 private:
  // The endpoint's handler interface (headkit/protocol/firmware_endpoint.hpp): called only
  // by the endpoint, from on_byte, after its checks (session, schema, decode), so no board
  // can skip them by calling command(Enable{}) itself (tests/compile_fail).
  struct Transmit;
  friend class protocol::FirmwareEndpoint<HeadController, Transmit>;
  void identify(protocol::Identify& id);
  void stats(protocol::Stats& s);
  void axis_model(uint8_t axis, protocol::AxisModelReport& report);
  void setpoint(const protocol::AxisTargets& t, uint32_t rx_time_us);
  void setpoint(const protocol::FixationTarget& t, uint32_t rx_time_us);
  NakReason command(const protocol::SetLimits& m);
  NakReason command(const protocol::SetGains& m);
  NakReason command(const protocol::SetTrajectory& m);
  NakReason command(const protocol::Enable& m);
  NakReason command(const protocol::Disable& m);
  NakReason command(const protocol::EStop& m);
  NakReason command(const protocol::TelemetryRequest& m);

  struct Axis {
    AxisConfig config;  // live: limits and gains can be changed by command
    EncoderObserver observer;
    AxisController controller;
    TrapezoidalTrajectory trajectory;
    AxisState state = AxisState::disabled;
    AxisState after_stop = AxisState::holding;  // where a stop (state stopping) ends
    Reference ref{0, 0, 0};
    // Enabled beyond a soft limit, the axis may only move back: the bound it is held to
    // is where it stood, tightened as it comes in.
    SoftLimits reach{0, 0};
    float trajectory_time_s = 0;
    // Pursuit: the streamed target is (position, velocity) at track_t0_us.
    float track_position_rad = 0, track_velocity_rad_s = 0, track_acceleration_rad_s2 = 0;
    uint32_t track_t0_us = 0, track_rx_us = 0;
    bool pursuit_pending = false;    // a catch-up saccade runs, then tracking
    uint32_t stop_settle_ticks = 0;  // a stop's reference at rest, the axis not yet
    // Measurement and fault detection.
    int32_t counts = 0, stuck_counts = 0;
    uint32_t stuck_ticks = 0, stuck_hard_ticks = 0, stall_ticks = 0;
    // The drive check: over a window of hard pushing one way, the speed change the model
    // expects against what the observer saw.
    uint32_t drive_ticks = 0;
    float drive_direction = 0, drive_start_velocity = 0, drive_expected_dv = 0;
    OscillationMonitor oscillation;
    ControlOutput output{0, 0, false};
  };
  struct Transmit {
    Board* board;
    void operator()(const uint8_t* bytes, size_t size) { board->serial_write(bytes, size); }
  };

  float joint_rad(const Axis& a, int32_t counts) const;
  int32_t pursuit_timeout_us() const { return static_cast<int32_t>(config_.pursuit_timeout_ms * 1000u); }
  // Driven by its loop (holding, moving, tracking, stopping).
  bool driven(const Axis& a) const;
  // Takes new targets: driven, and not on its way to disabled, fault or estop.
  bool accepts_targets(const Axis& a) const;
  float stop_deceleration(int axis) const { return config_.axes[axis].motion.max_acceleration; }
  int index_of(const Axis& a) const { return static_cast<int>(&a - axes_); }
  bool start_saccade(int axis, float target_rad);
  bool start_saccade(Axis& a, float target_rad);
  bool start_catch_up(Axis& a, float target_now_rad, float velocity_rad_s);
  // A controlled stop from where the reference is, ending in `then` (holding, disabled,
  // fault, estop); a stop already under way keeps the stronger ending.
  void stop_axis(Axis& a, AxisState then);
  void stop_all(AxisState then);
  void finish_stop(Axis& a);
  void brake_axis(Axis& a);
  void update_reference(Axis& a, uint32_t now_us);
  void update_reach(Axis& a);
  AxisController::VelocityBounds velocity_bounds(int axis) const;
  void check_axis_faults(int axis);
  bool drive_weaker_than_asked(Axis& a);
  // `trusted`: the axis's loop can still stop it (a fault elsewhere); else it is braked.
  void enter_fault(FaultCode code, int axis, int32_t detail, bool trusted);
  void report(FaultCode code, int axis, int32_t detail);
  void send_telemetry();
  void estop(int32_t reason);

  Board& board_;
  HeadConfig config_;
  float dt_s_;
  Axis axes_[kAxisCount];
  Transmit transmit_;
  protocol::FirmwareEndpoint<HeadController, Transmit> endpoint_;

  uint16_t faults_ = 0;  // latched until an enable clears them
  uint16_t events_ = 0;  // reported in the next telemetry frame, then cleared
  uint32_t last_host_frames_ = 0, last_host_us_ = 0;
  bool watchdog_fired_ = false;
  bool estop_input_was_ = false;
  uint32_t telemetry_period_ticks_ = 0, telemetry_countdown_ = 0;
  uint32_t last_rx_errors_ = 0;
  uint32_t tick_count_ = 0, overruns_ = 0;
  uint32_t telemetry_deferred_ = 0;
  static constexpr size_t kTelemetryBacklogLimit_bytes = 128;  // under three telemetry frames
  static constexpr float kPursuitAccelerationHorizon_s = 0.02f;
  // Frozen counts while pushing at 3x friction (not hard) are a fault after this many
  // times encoder_stuck_ms.
  static constexpr uint32_t kEncoderStuckFrictionFactor = 10;
  static constexpr uint32_t kDriveCheckTicks = 50;  // 5 ms at 10 kHz
  static constexpr float kRestSpeed_rad_s = 0.01f;  // 0.6 deg/s: a stop has ended
  static constexpr uint32_t kStopSettle_ms = 50;
  static constexpr float kDriveDeliveredShare = 0.4f;
  uint64_t tick_ns_sum_ = 0;
  uint32_t tick_ns_max_ = 0, tick_ns_count_ = 0;
};

}  // namespace headkit::firmware
