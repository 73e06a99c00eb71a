// SPDX-License-Identifier: MIT
#include "headkit/firmware/head_controller.hpp"

#include "headkit/firmware/angle_steps.hpp"
#include "headkit/firmware/gain_bounds.hpp"
#include "headkit/firmware/scalar.hpp"
#include "headkit/shared/encoder.hpp"
#include "headkit/shared/version.hpp"

#include <limits>

namespace headkit::firmware {
namespace {

using namespace protocol;

// Steps per ms -> rad/s; steps per ms^2 -> rad/s^2.
float rad_s_of(int32_t steps_per_ms) { return static_cast<float>(steps_per_ms) * kRadPerStep * 1e3f; }
float rad_s2_of(int32_t steps_per_ms2) { return static_cast<float>(steps_per_ms2) * kRadPerStep * 1e6f; }
float of_q16(int32_t q) { return static_cast<float>(q) / static_cast<float>(kQ16One); }
bool finite(float v) { return v == v && v - v == 0.0f; }

template <class T>
T saturate(float v, float lo, float hi) {
  return static_cast<T>(v < lo ? lo : (v > hi ? hi : v));
}

// Motion limits below 1 % of the board's would plan saccades of hours (and a float clock
// that stops advancing): refused.
constexpr float kSlowestMotionShare = 0.01f;  // 1 % of the board's velocity and acceleration
bool too_slow(const MotionLimits& m, const MotionLimits& board) {
  return m.max_velocity < kSlowestMotionShare * board.max_velocity ||
         m.max_acceleration < kSlowestMotionShare * board.max_acceleration;
}

// The telemetry's int16_t fields saturate at their type's range.
constexpr float kInt16Min_f = static_cast<float>(std::numeric_limits<int16_t>::min());
constexpr float kInt16Max_f = static_cast<float>(std::numeric_limits<int16_t>::max());
// Telemetry::rx_errors, a uint8_t count of receive errors since the last telemetry, saturates.
constexpr uint32_t kRxErrorsMax = std::numeric_limits<uint8_t>::max();

bool in_mask(uint8_t axis_mask, int axis) { return (axis_mask & (1u << axis)) != 0; }

// Homing looks for its switch (or stop) over the whole soft travel and this beyond each
// end: the hard stops sit a few degrees past the soft limits.
constexpr float kHomingTravelMargin_rad = 10.0f * kPi_f / 180.0f;
// Every angle an axis not yet homed could read (its counts are from wherever it powered up).
constexpr SoftLimits kUnknownLimits{-kPi_f, kPi_f};

}  // namespace

HeadController::HeadController(Board& board, const HeadConfig& config)
    : board_(board), config_(config), store_(board.config_flash()), transmit_{&board}, endpoint_(*this, transmit_) {
  // The saved configuration first: the loop rate it holds sets the period everything
  // below is configured for.
  HeadConfig staged = config_;
  load_saved_configuration(staged);
  refresh_geometry_hash();
  dt_s_ = 1.0f / static_cast<float>(config_.loop_rate_hz);
  supervisor_.configure(config_, watchdog_now_us());
  for (int i = 0; i < kAxisCount; ++i) {
    EncoderObserver& observer = observers_[i];
    observer.configure(config_.axes[i].observer_bandwidth_rad_s, dt_s_);
    counts_[i] = board.encoder_counts(i);
    observer.reset(joint_rad(i, counts_[i]));
    // The axis configured with the saved gains and soft limits, the board's saccade
    // limits (what stops decelerate at), then the saved saccade limits for saccades.
    const MotionLimits saccades = staged.axes[i].motion;
    staged.axes[i].motion = config_.axes[i].motion;
    motions_[i].configure(staged, i, observer.position());
    motions_[i].set_saccade_limits(saccades);
    supervisor_.rearm_axis(i, counts_[i]);
    const AxisConfig& a = config_.axes[i];  // the saved configuration's homing, if one was loaded
    AxisHoming::Travel travel;
    travel.span_rad = a.soft.max_rad - a.soft.min_rad + 2.0f * kHomingTravelMargin_rad;
    // The edge lies within a motor turn below the home mark (home_offset_rad).
    const float above = a.soft.max_rad - a.homing.home_offset_rad, below = a.homing.home_offset_rad - a.soft.min_rad;
    travel.motor_turn_rad = 2.0f * kPi_f * static_cast<float>(a.encoder.gear_den) /
                            static_cast<float>(a.encoder.gear_num);
    travel.switch_within_rad = (above > below ? above : below) + travel.motor_turn_rad + kHomingTravelMargin_rad;
    homing_[i].configure(a.homing, travel, a.model.torque_per_amp_Nm, config_.loop_rate_hz);
    homed_[i] = a.homing.method == HomingMethod::none;
  }
}

SoftLimits HeadController::known_reach(int axis) const {
  return homed_[axis] ? motions_[axis].reach() : kUnknownLimits;
}

float HeadController::joint_rad(int axis, int32_t counts) const {
  return rad_of_steps(fx::angle_of_counts(config_.axes[axis].encoder, counts).signed_steps());
}

// Called once, from tick(): inline.
inline AxisObservation HeadController::observation(int axis) const {
  const AxisMotion& m = motions_[axis];
  AxisObservation o;
  o.counts = counts_[axis];
  o.position_rad = observers_[axis].position();
  o.velocity_rad_s = observers_[axis].velocity();
  o.reference_rad = m.reference().position_rad;
  o.torque_Nm = m.output().torque_Nm;
  o.reach = known_reach(axis);
  return o;
}

void HeadController::tick() {
  // The ack of EnterBootloader went out with the bytes of the last on_byte(): the board
  // sends it and restarts (every axis disabled and at rest since the command).
  if (bootloader_requested_) board_.restart_into_bootloader();
  const uint32_t start_ns = board_.profile_ns();
  const uint32_t now = board_.now_us();
  endpoint_.set_now(now);
  board_.kick_watchdog();
  ++tick_count_;

  supervisor_.heard_from_host(endpoint_.rx_counters().frames, watchdog_now_us());
  carry_out(supervisor_.estop_input(board_.estop_input()));

  bool in_motion = false;
  for (int i = 0; i < kAxisCount; ++i) {
    counts_[i] = board_.encoder_counts(i);
    observers_[i].update(joint_rad(i, counts_[i]));
    motions_[i].observe(observers_[i].position(), observers_[i].velocity());
    in_motion = in_motion || motions_[i].in_motion();
  }
  carry_out(supervisor_.watchdog(in_motion, watchdog_now_us()));

  // Axis by axis: a fault found on one stops the axes after it before their loops run.
  for (int i = 0; i < kAxisCount; ++i) {
    if (motions_[i].update(now)) carry_out(supervisor_.check_axis(i, observation(i)));
    if (homing_[i].active()) update_homing(i, now);
  }
  for (int i = 0; i < kAxisCount; ++i) {
    const BridgeCommand b = bridge_of(i);
    board_.set_bridge(i, b.mode, b.duty);
  }
  if (pulse_.active()) {
    PulseReport r;
    if (pulse_.take_report(r)) endpoint_.send(r);
  }

  if (telemetry_period_ticks_ != 0 && --telemetry_countdown_ == 0) {
    telemetry_countdown_ = telemetry_period_ticks_;
    send_telemetry();
  }

  const uint32_t elapsed = board_.profile_ns() - start_ns;
  if (skip_tick_timing_) {  // a board whose tick ran into a flash stall: not this tick's cost
    skip_tick_timing_ = false;
    return;
  }
  tick_ns_sum_ += elapsed;
  ++tick_ns_count_;
  if (elapsed > tick_ns_max_) tick_ns_max_ = elapsed;
  if (static_cast<float>(elapsed) > dt_s_ * 1e9f) ++overruns_;
}

BridgeCommand HeadController::bridge_of(int axis) {
  if (pulse_.drives(axis)) {
    return pulse_.update(observers_[axis].position(), observers_[axis].velocity(), counts_[axis]);
  }
  BridgeCommand b = motions_[axis].bridge();
  b.duty *= static_cast<float>(config_.axes[axis].motor_direction);
  return b;
}

void HeadController::stop_all(AxisState then) {
  pulse_.cut(PulseEnding::stopped);
  for (AxisMotion& m : motions_) m.stop(then);
}

void HeadController::act_on(const Decision& d) {
  switch (d.response) {
    case Response::none: break;
    case Response::stop_moving_then_hold:
      for (AxisMotion& m : motions_) {
        if (m.in_motion()) m.stop(AxisState::holding);
      }
      break;
    case Response::stop_all_then_estop: stop_all(AxisState::estop); break;
    case Response::brake_axis_stop_others:
      motions_[d.axis].brake();
      stop_all(AxisState::fault);
      break;
  }
  // A broken count loses the position: that axis is homed again before it aims.
  if (d.code == FaultCode::encoder && d.response != Response::none && d.axis < kAxisCount &&
      config_.axes[d.axis].homing.method != HomingMethod::none) {
    homed_[d.axis] = false;
  }
  if (d.report) report(d.code, d.axis, d.detail);
}

AxisHoming::Seen HeadController::seen_by_homing(int axis) {
  AxisHoming::Seen seen;
  seen.switch_covered = board_.home_switch(axis);
  seen.index = board_.index_latch(axis);
  seen.counts = counts_[axis];
  seen.position_rad = observers_[axis].position();
  seen.velocity_rad_s = observers_[axis].velocity();
  return seen;
}

void HeadController::update_homing(int axis, uint32_t now_us) {
  const AxisHoming::Outcome o = homing_[axis].update(motions_[axis], seen_by_homing(axis), now_us);
  switch (o.kind) {
    case AxisHoming::Outcome::Kind::running: return;
    case AxisHoming::Outcome::Kind::homed:
      set_zero(axis, o.mark_counts);
      motions_[axis].end_seek();
      send_home_report(axis, FaultCode::encoder, false, now_us);
      return;
    case AxisHoming::Outcome::Kind::failed:
      send_home_report(axis, o.fault, true, now_us);
      carry_out(supervisor_.homing_failed(o.fault, axis, static_cast<int32_t>(homing_[axis].step())));
      return;
    case AxisHoming::Outcome::Kind::abandoned: send_home_report(axis, FaultCode::encoder, true, now_us); return;
  }
}

// The home mark reads home_offset_rad from now on: the encoder's zero moves, and with it
// every position the axis holds (the same motion, renamed).
void HeadController::set_zero(int axis, int32_t mark_counts) {
  fx::EncoderConfig& e = config_.axes[axis].encoder;
  const float before_rad = joint_rad(axis, counts_[axis]);
  fx::EncoderConfig from_zero = e;
  from_zero.zero_offset_counts = 0;
  const float home_rad = config_.axes[axis].homing.home_offset_rad;
  e.zero_offset_counts = mark_counts -
                         fx::counts_of_angle(from_zero, fx::Angle{static_cast<uint32_t>(steps_of(home_rad))});
  float delta_rad = joint_rad(axis, counts_[axis]) - before_rad;
  if (delta_rad > kPi_f) delta_rad -= 2.0f * kPi_f;
  if (delta_rad < -kPi_f) delta_rad += 2.0f * kPi_f;
  observers_[axis].shift(delta_rad);
  motions_[axis].observe(observers_[axis].position(), observers_[axis].velocity());
  motions_[axis].shift_origin(delta_rad);
  homed_[axis] = true;
}

void HeadController::send_home_report(int axis, FaultCode fault, bool failed, uint32_t now_us) {
  const AxisHoming& h = homing_[axis];
  HomeReport r;
  r.axis = static_cast<uint8_t>(axis);
  r.step = static_cast<uint8_t>(failed ? h.step() : HomingStep::done);
  r.fault = failed ? static_cast<uint8_t>(fault) : 0;
  r.switch_counts = h.switch_counts();
  r.index_counts = h.index_counts();
  r.zero_offset_counts = config_.axes[axis].encoder.zero_offset_counts;
  const uint32_t ms = static_cast<uint32_t>(now_us - h.started_us()) / 1000u;
  constexpr uint32_t kLongest_ms = std::numeric_limits<uint16_t>::max();  // HomeReport::duration_ms saturates
  r.duration_ms = static_cast<uint16_t>(ms > kLongest_ms ? kLongest_ms : ms);
  endpoint_.send(r);
}

void HeadController::report(FaultCode code, int axis, int32_t detail) {
  FaultReport r;
  r.code = static_cast<uint8_t>(code);
  r.axis = static_cast<uint8_t>(axis);
  r.detail = detail;
  events_ |= fault_bit(code);
  endpoint_.send(r);
}

void HeadController::send_telemetry() {
  // A link slower than the telemetry rate (QEMU's UART, a congested USB bridge) gets
  // fewer frames, each fresh, instead of ever older ones; the events wait for the next.
  if (board_.serial_tx_backlog() > kTelemetryBacklogLimit_bytes) {
    ++telemetry_deferred_;
    return;
  }
  Telemetry t;
  for (int i = 0; i < kAxisCount; ++i) {
    const AxisMotion& m = motions_[i];
    t.position[i] = fx::angle_of_counts(config_.axes[i].encoder, counts_[i]).signed_steps();
    const float error_steps = (m.reference().position_rad - observers_[i].position()) * kStepsPerRad;
    t.following_error[i] = saturate<int16_t>(error_steps / Telemetry::kFollowingErrorStepsPerUnit, kInt16Min_f,
                                             kInt16Max_f);
    const float velocity_steps_s = observers_[i].velocity() * kStepsPerRad;
    t.velocity[i] = saturate<int16_t>(velocity_steps_s / Telemetry::kVelocityStepsPerSecondPerUnit, kInt16Min_f,
                                      kInt16Max_f);
    t.effort[i] = saturate<int8_t>(100.0f * m.output().torque_Nm / m.config().model.max_torque_Nm(), -100.0f, 100.0f);
    t.state[i] = static_cast<uint8_t>(pulse_.drives(i) ? AxisState::pulse : m.state());
  }
  for (int i = 0; i < kAxisCount; ++i) {
    if (homed_[i]) t.homed_mask = static_cast<uint8_t>(t.homed_mask | (1u << i));
  }
  t.faults = static_cast<uint16_t>(supervisor_.faults() | events_);
  events_ = 0;
  const FrameCounters& c = endpoint_.rx_counters();
  const uint32_t errors = c.bad_crc + c.bad_stuffing + c.too_long + c.too_short;
  const uint32_t new_errors = errors - last_rx_errors_;
  last_rx_errors_ = errors;
  t.rx_errors = static_cast<uint8_t>(new_errors > kRxErrorsMax ? kRxErrorsMax : new_errors);
  endpoint_.send(t);
}

// ---- the endpoint's handler ----

void HeadController::identify(Identify& id) {
  id.firmware_build.set("headkit-fw " HEADKIT_VERSION_STRING);
  id.board.set(config_.board_name);
  id.axis_count = kAxisCount;
  id.axis_name_0.set(motions_[0].config().name);
  id.axis_name_1.set(motions_[1].config().name);
  id.axis_name_2.set(motions_[2].config().name);
  for (int i = 0; i < kAxisCount; ++i) {
    const AxisConfig& c = motions_[i].config();
    id.joint_min[i] = steps_of(c.soft.min_rad);
    id.joint_max[i] = steps_of(c.soft.max_rad);
    id.counts_per_rev[i] = static_cast<int32_t>(c.encoder.counts_per_turn_num() / c.encoder.gear_den);
  }
  id.loop_rate_hz = config_.loop_rate_hz;
}

void HeadController::stats(Stats& s) {
  s.loop_time_max_ns = tick_ns_max_;
  s.loop_time_mean_ns = tick_ns_count_ ? static_cast<uint32_t>(tick_ns_sum_ / tick_ns_count_) : 0;
  const float load = static_cast<float>(s.loop_time_mean_ns) * 1e-9f / dt_s_ * 1000.0f;
  s.cpu_load_permille = saturate<uint16_t>(load, 0.0f, 1000.0f);
  s.loop_rate_hz = config_.loop_rate_hz;
  s.ticks = tick_count_;
  s.overruns = overruns_;
  s.reset_cause = static_cast<uint8_t>(board_.reset_cause());
  const Board::StackUse stack = board_.stack_use();
  s.stack_size_bytes = stack.size_bytes;
  s.stack_used_bytes = stack.used_bytes < stack.size_bytes ? stack.used_bytes : stack.size_bytes;
  s.brown_out_threshold_mV = board_.brown_out_threshold_mV();
  tick_ns_sum_ = 0;
  tick_ns_count_ = 0;
  tick_ns_max_ = 0;
}

void HeadController::axis_model(uint8_t axis, AxisModelReport& r) {
  const AxisConfig& c = motions_[axis].config();
  r.inertia_kgm2 = c.model.inertia_kgm2;
  r.torque_per_amp_Nm = c.model.torque_per_amp_Nm;
  r.volts_per_rad_s = c.model.volts_per_rad_s;
  r.resistance_ohm = c.model.resistance_ohm;
  r.supply_V = c.model.supply_V;
  r.current_limit_A = c.model.current_limit_A;
  r.coulomb_friction_Nm = c.model.coulomb_friction_Nm;
  r.viscous_friction_Nms = c.model.viscous_friction_Nms;
  r.position_kp_per_s = c.gains.position_kp_per_s;
  r.velocity_kp_Nms = c.gains.velocity_kp_Nms;
  r.velocity_ki_Nm_per_rad = c.gains.velocity_ki_Nm_per_rad;
  r.acceleration_ff = c.gains.acceleration_ff;
  r.integrator_limit_Nm = c.gains.integrator_limit_Nm;
  r.max_velocity_rad_s = config_.axes[axis].motion.max_velocity;
  r.max_acceleration_rad_s2 = config_.axes[axis].motion.max_acceleration;
  r.soft_min_rad = c.soft.min_rad;
  r.soft_max_rad = c.soft.max_rad;
  const AxisConfig& wiring = config_.axes[axis];
  r.motor_sign = static_cast<int8_t>(wiring.motor_direction);
  r.encoder_sign = static_cast<int8_t>(wiring.encoder.direction);
  r.wiring_confirmed = wiring.wiring_confirmed ? 1 : 0;
}

void HeadController::setpoint(const AxisTargets& t, uint32_t rx_time_us) {
  // The whole setpoint or nothing: a target beyond a soft limit is refused for every axis.
  float target[kAxisCount];
  for (int i = 0; i < kAxisCount; ++i) {
    target[i] = rad_of_steps(t.angle[i]);
    if (motions_[i].accepts_targets() && !homed_[i]) {  // where it is, it cannot know
      report(FaultCode::target_unhomed, i, t.angle[i]);
      return;
    }
    if (motions_[i].accepts_targets() && !motions_[i].config().soft.contains(target[i])) {
      report(FaultCode::target_rejected, i, t.angle[i]);
      return;
    }
  }
  const bool pursuit = (t.flags & AxisTargets::kHasVelocity) != 0;
  // An apply-at time is 24 bits of MCU time, as frame stamps are: nearest to now.
  const uint32_t t0 = (t.flags & AxisTargets::kHasApplyTime)
                          ? rx_time_us + static_cast<uint32_t>(time_offset_us(t.apply_at_us, rx_time_us))
                          : rx_time_us;
  // A pursuit target says where the target is at t0. One that arrives more than the
  // pursuit timeout from its instant (a link backed up by hundreds of ms) would be
  // extrapolated that far: refused and reported, so the axes are never sent chasing it.
  const int32_t lateness_us = static_cast<int32_t>(rx_time_us - t0);
  if (pursuit && (lateness_us > pursuit_timeout_us() || lateness_us < -pursuit_timeout_us())) {
    report(FaultCode::target_late, kAxisCount, lateness_us);  // the whole setpoint
    return;
  }
  for (int i = 0; i < kAxisCount; ++i) {
    AxisMotion& m = motions_[i];
    if (!m.accepts_targets()) continue;
    bool accepted = false;
    if (pursuit) {
      PursuitTarget p;
      p.position_rad = target[i];
      p.velocity_rad_s = rad_s_of(t.velocity[i]);
      p.instant_us = t0;
      p.received_us = rx_time_us;
      accepted = m.pursue(p);
    } else {
      accepted = m.start_saccade(target[i]);
    }
    if (!accepted) report(FaultCode::target_rejected, i, t.angle[i]);
  }
}

void HeadController::setpoint(const FixationTarget& t, uint32_t) {
  // Centre the pixel in that eye: new altitude and that eye's azimuth, by the shared
  // fixed-point code, from where the head is now.
  const int az_axis = t.eye == 0 ? 1 : 2;
  AxisMotion& alt = motions_[0];
  AxisMotion& az = motions_[az_axis];
  if (!alt.accepts_targets() || !az.accepts_targets()) return;
  if (!homed_[0] || !homed_[az_axis]) {
    report(FaultCode::target_unhomed, homed_[0] ? az_axis : 0, 0);
    return;
  }
  if (t.geometry_hash != geometry_hash_) {
    // The host found some other geometry agreeing with its own: centring the pixel by
    // these constants would not be the move it computed.
    report(FaultCode::geometry_mismatch, az_axis, static_cast<int32_t>(geometry_hash_));
    return;
  }
  const fx::Angle alt_now = fx::Angle{static_cast<uint32_t>(steps_of(observers_[0].position()))};
  const fx::Angle az_now = fx::Angle{static_cast<uint32_t>(steps_of(observers_[az_axis].position()))};
  fx::Pixel pixel{fx::Pixels::from_raw(t.pixel_x), fx::Pixels::from_raw(t.pixel_y)};
  fx::Angle new_alt, new_az;
  fx::centre_pixel(config_.camera, alt_now, az_now, pixel, new_alt, new_az);
  const float alt_rad = rad_of_steps(new_alt.signed_steps());
  const float az_rad = rad_of_steps(new_az.signed_steps());
  if (!alt.config().soft.contains(alt_rad)) {
    report(FaultCode::target_rejected, 0, new_alt.signed_steps());
    return;
  }
  if (!az.config().soft.contains(az_rad)) {
    report(FaultCode::target_rejected, az_axis, new_az.signed_steps());
    return;
  }
  if (!alt.start_saccade(alt_rad)) report(FaultCode::target_rejected, 0, new_alt.signed_steps());
  if (!az.start_saccade(az_rad)) report(FaultCode::target_rejected, az_axis, new_az.signed_steps());
}

NakReason HeadController::check_gains(int axis, const AxisGains& g, uint32_t loop_rate_hz) const {
  const AxisConfig& board = config_.axes[axis];
  return firmware::check_gains(g, board.model, gain_bounds(board.observer_bandwidth_rad_s, loop_rate_hz)) ==
                 GainField::none
             ? NakReason{}
             : NakReason::out_of_range;
}

NakReason HeadController::check_limits(int axis, const SoftLimits& soft, const MotionLimits& saccades) const {
  const AxisConfig& board = config_.axes[axis];
  if (!(soft.min_rad < soft.max_rad)) return NakReason::out_of_range;  // NaN too
  // Limits can only narrow what the board's configuration allows.
  if (soft.min_rad < board.soft.min_rad || soft.max_rad > board.soft.max_rad ||
      saccades.max_velocity > board.motion.max_velocity || saccades.max_acceleration > board.motion.max_acceleration) {
    return NakReason::beyond_limits;
  }
  return too_slow(saccades, board.motion) ? NakReason::out_of_range : NakReason{};
}

NakReason HeadController::check_saccade_limits(int axis, const MotionLimits& saccades) const {
  const AxisConfig& board = config_.axes[axis];
  if (!finite(saccades.max_velocity) || !finite(saccades.max_acceleration) ||
      saccades.max_velocity > board.motion.max_velocity || saccades.max_acceleration > board.motion.max_acceleration) {
    return NakReason::beyond_limits;
  }
  return too_slow(saccades, board.motion) ? NakReason::out_of_range : NakReason{};
}

NakReason HeadController::apply_limits(int axis, const SoftLimits& soft, const MotionLimits& saccades) {
  const NakReason r = check_limits(axis, soft, saccades);
  if (r != NakReason{}) return r;
  // Taken only where the axis is inside them, and the motion under way already respects them.
  return motions_[axis].set_limits(soft, saccades) ? NakReason{} : NakReason::beyond_limits;
}

NakReason HeadController::command(const SetLimits& m) {
  SoftLimits soft;
  soft.min_rad = rad_of_steps(m.min_angle);
  soft.max_rad = rad_of_steps(m.max_angle);
  MotionLimits saccades;
  saccades.max_velocity = rad_s_of(m.max_velocity);
  saccades.max_acceleration = rad_s2_of(m.max_acceleration);
  return apply_limits(m.axis, soft, saccades);
}

NakReason HeadController::command(const SetGains& m) {
  AxisGains g;
  g.position_kp_per_s = of_q16(m.position_kp);
  g.velocity_kp_Nms = of_q16(m.velocity_kp);
  g.velocity_ki_Nm_per_rad = of_q16(m.velocity_ki);
  g.acceleration_ff = of_q16(m.acceleration_ff);
  g.integrator_limit_Nm = of_q16(m.integrator_limit);
  const NakReason r = check_gains(m.axis, g, config_.loop_rate_hz);
  if (r == NakReason{}) motions_[m.axis].set_gains(g);
  return r;
}

NakReason HeadController::command(const SetTrajectory& m) {
  if (m.max_jerk != 0) return NakReason::out_of_range;  // this build plans trapezoids only
  MotionLimits saccades;
  saccades.max_velocity = rad_s_of(m.max_velocity);
  saccades.max_acceleration = rad_s2_of(m.max_acceleration);
  const NakReason r = check_saccade_limits(m.axis, saccades);
  // A saccade under way keeps its plan (inside the soft limits whatever these are); stops
  // decelerate at the board's limit, never at these.
  if (r == NakReason{}) motions_[m.axis].set_saccade_limits(saccades);
  return r;
}

NakReason HeadController::command(const Enable& m) {
  if (board_.estop_input()) return NakReason::faulted;
  if (bootloader_requested_) return NakReason::not_disabled;  // restarting into the bootloader
  for (int i = 0; i < kAxisCount; ++i) {
    if (!in_mask(m.axis_mask, i)) continue;
    // A loop closed with the motor's or the encoder's sign wrong is positive feedback.
    if (!config_.axes[i].wiring_confirmed) return NakReason::wiring_unconfirmed;
    if (pulse_.drives(i)) return NakReason::not_at_rest;
  }
  // A braked or released axis still moving (an overspeed just braked, a coasting axis)
  // would be caught by the loop only where it is: past where it was. Wait for rest.
  for (int i = 0; i < kAxisCount; ++i) {
    if (in_mask(m.axis_mask, i) && motions_[i].turning_unpowered()) return NakReason::not_at_rest;
  }
  // Each axis holds where it is (a fault or e-stop cleared by this enable), its checks
  // afresh; a stop under way runs on to rest, then holds.
  for (int i = 0; i < kAxisCount; ++i) {
    if (in_mask(m.axis_mask, i) && motions_[i].enable()) supervisor_.rearm_axis(i, counts_[i]);
  }
  bool any_latched = false;
  for (const AxisMotion& a : motions_) any_latched = any_latched || a.latched();
  if (!any_latched) supervisor_.clear_latched();
  supervisor_.restart_watchdog(watchdog_now_us());
  return NakReason{};
}

NakReason HeadController::command(const Disable& m) {
  // Brought to rest under control first, then the bridge released; a latched fault or
  // e-stop stays latched (braked). A bring-up pulse on one of them brakes to rest.
  if (pulse_.active() && in_mask(m.axis_mask, pulse_.axis())) pulse_.cut(PulseEnding::stopped);
  for (int i = 0; i < kAxisCount; ++i) {
    if (in_mask(m.axis_mask, i)) motions_[i].stop(AxisState::disabled);
  }
  return NakReason{};
}

NakReason HeadController::command(const EStop& m) {
  carry_out(supervisor_.estop_command(m.reason));
  return NakReason{};
}

NakReason HeadController::command(const TelemetryRequest& m) {
  if (m.rate_hz > config_.loop_rate_hz) return NakReason::out_of_range;
  telemetry_period_ticks_ = m.rate_hz == 0 ? 0 : config_.loop_rate_hz / m.rate_hz;
  telemetry_countdown_ = telemetry_period_ticks_;
  return NakReason{};
}

// A bring-up pulse: only on a disabled axis at rest, one at a time, and only one whose
// reach is safe with a dead encoder (BringUpPulse::check).
NakReason HeadController::command(const OpenLoopPulse& m) {
  if (board_.estop_input()) return NakReason::faulted;
  const int i = m.axis;
  // Restarting into the bootloader: every axis stays disabled and at rest until then.
  if (bootloader_requested_ || pulse_.active() || !axis_disabled_at_rest(i)) return NakReason::not_disabled;
  BringUpPulse::Request r;
  r.axis = i;
  r.volts = m.volts;
  r.duration_s = static_cast<float>(m.duration_ms) * 1e-3f;
  r.max_travel_rad = rad_of_steps(m.max_travel);
  AxisConfig axis = config_.axes[i];                                   // the wiring ...
  axis.soft = homed_[i] ? motions_[i].config().soft : kUnknownLimits;  // ... and the limits in force
  switch (BringUpPulse::check(r, axis, observers_[i].position())) {
    case BringUpPulse::Refusal::none: break;
    case BringUpPulse::Refusal::out_of_range: return NakReason::out_of_range;
    case BringUpPulse::Refusal::beyond_limits: return NakReason::beyond_limits;
  }
  pulse_.start(r, axis, observers_[i].position(), counts_[i], dt_s_);
  return NakReason{};
}

NakReason HeadController::command(const EnterBootloader&) {
  if (!board_.has_bootloader()) return NakReason::no_bootloader;
  if (!all_disabled_at_rest()) return NakReason::not_disabled;
  bootloader_requested_ = true;
  return NakReason{};
}

bool HeadController::axis_disabled_at_rest(int axis) const {
  return !pulse_.drives(axis) && motions_[axis].state() == AxisState::disabled &&
         abs_f(observers_[axis].velocity()) < BringUpPulse::kRestSpeed_rad_s;
}

bool HeadController::all_disabled_at_rest() const {
  for (int i = 0; i < kAxisCount; ++i) {
    if (!axis_disabled_at_rest(i)) return false;
  }
  return true;
}

NakReason HeadController::apply_wiring(int axis, int32_t motor_sign, int32_t encoder_sign, bool confirmed) {
  if (pulse_.drives(axis) || motions_[axis].state() != AxisState::disabled) return NakReason::not_disabled;
  AxisConfig& a = config_.axes[axis];
  a.motor_direction = motor_sign > 0 ? 1 : -1;  // checked: +1 or -1
  a.encoder.direction = encoder_sign > 0 ? 1 : -1;
  a.wiring_confirmed = confirmed;
  // The joint angle's sign may have changed: the observer starts again where the axis is,
  // and its zero is to be found again.
  if (a.homing.method != HomingMethod::none) homed_[axis] = false;
  observers_[axis].reset(joint_rad(axis, counts_[axis]));
  motions_[axis].observe(observers_[axis].position(), 0.0f);
  return NakReason{};
}

NakReason HeadController::command(const SetWiring& m) {
  return apply_wiring(m.axis, m.motor_sign, m.encoder_sign, true);
}

// Homing: every axis in the mask holding at rest, all at once (an axis homed already is
// homed again; one whose position the board trusts, HomingMethod::none, is homed now).
NakReason HeadController::command(const Home& m) {
  if (board_.estop_input()) return NakReason::faulted;
  for (int i = 0; i < kAxisCount; ++i) {
    if (!in_mask(m.axis_mask, i)) continue;
    if (motions_[i].state() != AxisState::holding || homing_[i].active() ||
        abs_f(observers_[i].velocity()) > AxisMotion::kRestSpeed_rad_s) {
      return NakReason::not_holding;
    }
  }
  const uint32_t now = board_.now_us();
  for (int i = 0; i < kAxisCount; ++i) {
    if (!in_mask(m.axis_mask, i)) continue;
    homing_[i].start(motions_[i], seen_by_homing(i), now);
    if (config_.axes[i].homing.method == HomingMethod::none) {
      homed_[i] = true;
      send_home_report(i, FaultCode::encoder, false, now);
    }
  }
  supervisor_.restart_watchdog(watchdog_now_us());
  return NakReason{};
}

}  // namespace headkit::firmware
