// The control core: three axes under one supervisor, served over the protocol. A board
// feeds it received bytes (on_byte) and calls tick() at the loop rate; it reads the
// encoders and drives the bridges through Board. Per tick and axis: the encoder observer,
// the reference (saccade trajectory, pursuit of a streamed target, or hold), the cascaded
// loop, the fault checks. The supervisor never plans or follows a reference beyond a soft
// limit, stops the head under control when the host goes quiet, and switches every motor
// off on an encoder fault, a stall, a limit breach or an e-stop.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "headkit/firmware/axis_controller.hpp"
#include "headkit/firmware/board.hpp"
#include "headkit/firmware/encoder_observer.hpp"
#include "headkit/firmware/head_config.hpp"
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

  // The endpoint's handler interface (protocol/firmware_endpoint.hpp).
  void identify(protocol::Identify& id);
  void stats(protocol::Stats& s);
  void setpoint(const protocol::AxisTargets& t, uint32_t rx_time_us);
  void setpoint(const protocol::FixationTarget& t, uint32_t rx_time_us);
  NakReason command(const protocol::SetLimits& m);
  NakReason command(const protocol::SetGains& m);
  NakReason command(const protocol::SetTrajectory& m);
  NakReason command(const protocol::Enable& m);
  NakReason command(const protocol::Disable& m);
  NakReason command(const protocol::EStop& m);
  NakReason command(const protocol::TelemetryRequest& m);

 private:
  struct Axis {
    AxisConfig config;  // live: limits and gains can be changed by command
    EncoderObserver observer;
    AxisController controller;
    TrapezoidalTrajectory trajectory;
    AxisState state = AxisState::disabled;
    Reference ref{0, 0, 0};
    float trajectory_time_s = 0;
    // Pursuit: the streamed target is (position, velocity) at track_t0_us.
    float track_position_rad = 0, track_velocity_rad_s = 0, track_acceleration_rad_s2 = 0;
    uint32_t track_t0_us = 0, track_rx_us = 0;
    bool pursuit_pending = false;  // a catch-up saccade runs, then tracking
    // Measurement and fault detection.
    int32_t counts = 0, stuck_counts = 0;
    uint32_t stuck_ticks = 0, stall_ticks = 0;
    ControlOutput output{0, 0, false};
  };
  struct Transmit {
    Board* board;
    void operator()(const uint8_t* bytes, size_t size) { board->serial_write(bytes, size); }
  };

  float joint_rad(const Axis& a, int32_t counts) const;
  int32_t pursuit_timeout_us() const { return static_cast<int32_t>(config_.pursuit_timeout_ms * 1000u); }
  bool enabled(const Axis& a) const;
  bool start_saccade(int axis, float target_rad);
  bool start_saccade(Axis& a, float target_rad);
  bool start_catch_up(Axis& a, float target_now_rad, float velocity_rad_s);
  void start_controlled_stop(Axis& a);
  void update_reference(Axis& a, uint32_t now_us);
  void check_axis_faults(int axis);
  void enter_fault(FaultCode code, int axis, int32_t detail);
  void report(FaultCode code, int axis, int32_t detail);
  void send_telemetry();
  void all_motors_off(AxisState state);

  Board& board_;
  HeadConfig config_;
  float dt_s_;
  Axis axes_[kAxisCount];
  Transmit transmit_;
  protocol::FirmwareEndpoint<HeadController, Transmit> endpoint_;

  uint16_t faults_ = 0;         // latched until an enable clears them
  uint16_t events_ = 0;         // reported in the next telemetry frame, then cleared
  uint32_t last_host_frames_ = 0, last_host_us_ = 0;
  bool watchdog_fired_ = false;
  uint32_t telemetry_period_ticks_ = 0, telemetry_countdown_ = 0;
  uint32_t last_rx_errors_ = 0;
  uint32_t tick_count_ = 0, overruns_ = 0;
  uint32_t telemetry_deferred_ = 0;
  static constexpr size_t kTelemetryBacklogLimit_bytes = 128;  // under three telemetry frames
  static constexpr float kPursuitAccelerationHorizon_s = 0.02f;
  uint64_t tick_ns_sum_ = 0;
  uint32_t tick_ns_max_ = 0, tick_ns_count_ = 0;
};

}  // namespace headkit::firmware
