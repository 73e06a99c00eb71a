#include "headkit/firmware/head_controller.hpp"

#include "headkit/shared/encoder.hpp"

namespace headkit::firmware {
namespace {

using namespace protocol;

constexpr float kRadPerStep = 2.0f * kPi / 4294967296.0f;
constexpr float kStepsPerRad = 4294967296.0f / (2.0f * kPi);

float abs_f(float v) { return v < 0 ? -v : v; }
float clamp(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }
bool finite(float v) { return v == v && v - v == 0.0f; }

int32_t steps_of(float rad) {
  const float s = rad * kStepsPerRad;
  if (s >= 2147483520.0f) return 2147483647;
  if (s <= -2147483520.0f) return -2147483647 - 1;
  return static_cast<int32_t>(s);
}
float rad_of_steps(int32_t steps) { return static_cast<float>(steps) * kRadPerStep; }
// Steps per ms -> rad/s; steps per ms^2 -> rad/s^2.
float rad_s_of(int32_t steps_per_ms) { return static_cast<float>(steps_per_ms) * kRadPerStep * 1e3f; }
float rad_s2_of(int32_t steps_per_ms2) { return static_cast<float>(steps_per_ms2) * kRadPerStep * 1e6f; }
float of_q16(int32_t q) { return static_cast<float>(q) / 65536.0f; }

template <class T>
T saturate(float v, float lo, float hi) {
  return static_cast<T>(v < lo ? lo : (v > hi ? hi : v));
}

constexpr uint16_t kLatchedFaults = fault_bit(FaultCode::encoder) | fault_bit(FaultCode::stall) |
                                    fault_bit(FaultCode::position_limit) | fault_bit(FaultCode::estop);

}  // namespace

HeadController::HeadController(Board& board, const HeadConfig& config)
    : board_(board),
      config_(config),
      dt_s_(1.0f / static_cast<float>(config.loop_rate_hz)),
      transmit_{&board},
      endpoint_(*this, transmit_) {
  for (int i = 0; i < kAxisCount; ++i) {
    Axis& a = axes_[i];
    a.config = config.axes[i];
    a.observer.configure(a.config.observer_bandwidth_rad_s, dt_s_);
    a.controller.configure(a.config.model, a.config.gains, dt_s_);
    a.counts = board.encoder_counts(i);
    a.stuck_counts = a.counts;
    a.observer.reset(joint_rad(a, a.counts));
    a.ref = {a.observer.position(), 0, 0};
  }
  last_host_us_ = board.now_us();
}

float HeadController::joint_rad(const Axis& a, int32_t counts) const {
  return rad_of_steps(fx::angle_of_counts(a.config.encoder, counts).signed_steps());
}

bool HeadController::enabled(const Axis& a) const {
  return a.state == AxisState::holding || a.state == AxisState::moving || a.state == AxisState::tracking ||
         a.state == AxisState::stopping;
}

void HeadController::tick() {
  const uint32_t start_ns = board_.profile_ns();
  const uint32_t now = board_.now_us();
  endpoint_.set_now(now);
  board_.kick_watchdog();
  ++tick_count_;

  // Any frame from the host, good or not a command, proves it is there.
  const uint32_t frames = endpoint_.rx_counters().frames;
  if (frames != last_host_frames_) {
    last_host_frames_ = frames;
    last_host_us_ = now;
    if (watchdog_fired_) {
      watchdog_fired_ = false;
      faults_ &= static_cast<uint16_t>(~fault_bit(FaultCode::watchdog));
    }
  }

  if (board_.estop_input() && !(faults_ & fault_bit(FaultCode::estop))) {
    all_motors_off(AxisState::estop);
    faults_ |= fault_bit(FaultCode::estop);
    report(FaultCode::estop, kAxisCount, 1);
  }

  bool moving = false;
  for (Axis& a : axes_) {
    a.observer.update(joint_rad(a, a.counts = board_.encoder_counts(static_cast<int>(&a - axes_))));
    moving = moving || a.state == AxisState::moving || a.state == AxisState::tracking;
  }

  if (moving && now - last_host_us_ > config_.watchdog_ms * 1000u && !watchdog_fired_) {
    watchdog_fired_ = true;
    faults_ |= fault_bit(FaultCode::watchdog);
    for (Axis& a : axes_) {
      if (a.state == AxisState::moving || a.state == AxisState::tracking) start_controlled_stop(a);
    }
    report(FaultCode::watchdog, kAxisCount, static_cast<int32_t>(now - last_host_us_));
  }

  for (int i = 0; i < kAxisCount; ++i) {
    Axis& a = axes_[i];
    if (!enabled(a)) {
      board_.set_motor(i, false, 0.0f);
      continue;
    }
    update_reference(a, now);
    a.output = a.controller.update(a.ref, a.observer.position(), a.observer.velocity());
    check_axis_faults(i);
    if (enabled(a)) board_.set_motor(i, true, a.output.voltage_V / a.config.model.supply_V);
  }

  if (telemetry_period_ticks_ != 0 && --telemetry_countdown_ == 0) {
    telemetry_countdown_ = telemetry_period_ticks_;
    send_telemetry();
  }

  const uint32_t elapsed = board_.profile_ns() - start_ns;
  tick_ns_sum_ += elapsed;
  ++tick_ns_count_;
  if (elapsed > tick_ns_max_) tick_ns_max_ = elapsed;
  if (static_cast<float>(elapsed) > dt_s_ * 1e9f) ++overruns_;
}

void HeadController::update_reference(Axis& a, uint32_t now_us) {
  switch (a.state) {
    case AxisState::moving:
    case AxisState::stopping: {
      a.trajectory_time_s += dt_s_;
      const TrajectoryPoint p = a.trajectory.at(a.trajectory_time_s);
      a.ref = {p.position, p.velocity, p.acceleration};
      if (a.trajectory_time_s >= a.trajectory.duration()) {
        if (a.pursuit_pending && a.state == AxisState::moving) {
          a.pursuit_pending = false;
          a.state = AxisState::tracking;
        } else {
          a.state = AxisState::holding;
        }
      }
      break;
    }
    case AxisState::tracking: {
      // No new target for the timeout, or the last one's instant that long past: the
      // extrapolation would be a guess, so stop under control.
      const int32_t since_stamp_us = static_cast<int32_t>(now_us - a.track_t0_us);
      const int32_t since_arrival_us = static_cast<int32_t>(now_us - a.track_rx_us);
      if (since_arrival_us > pursuit_timeout_us() || since_stamp_us > pursuit_timeout_us()) {
        start_controlled_stop(a);
        return;
      }
      const float t = static_cast<float>(since_stamp_us) * 1e-6f;
      // Along the streamed velocity and the acceleration of successive velocities; the
      // acceleration only over the next 20 ms (two updates at 100 Hz), after which it is
      // a guess: then on at the velocity reached.
      const float t_accel = clamp(t, -kPursuitAccelerationHorizon_s, kPursuitAccelerationHorizon_s);
      const float accel = a.track_acceleration_rad_s2;
      float p = a.track_position_rad + a.track_velocity_rad_s * t + accel * t_accel * (t - 0.5f * t_accel);
      float v = a.track_velocity_rad_s + accel * t_accel;
      // Never follow past a soft limit: stop at it.
      if (p <= a.config.soft.min_rad || p >= a.config.soft.max_rad) {
        p = clamp(p, a.config.soft.min_rad, a.config.soft.max_rad);
        v = 0.0f;
      }
      // A target that jumped away (a new stream, a late or mistimed stamp) is never
      // stepped to: it is caught by a saccade within the limits, then tracked again.
      if (abs_f(p - a.ref.position_rad) > config_.pursuit_capture_rad) {
        if (!start_catch_up(a, p, v)) start_controlled_stop(a);
        return;
      }
      a.ref = {p, v, a.track_acceleration_rad_s2};
      break;
    }
    default:
      a.ref.velocity_rad_s = 0;
      a.ref.acceleration_rad_s2 = 0;
      break;
  }
}

bool HeadController::start_saccade(int axis, float target_rad) { return start_saccade(axes_[axis], target_rad); }

bool HeadController::start_saccade(Axis& a, float target_rad) {
  if (!a.config.soft.contains(target_rad)) return false;
  TrapezoidalTrajectory plan;
  if (!plan.plan(a.ref.position_rad, a.ref.velocity_rad_s, target_rad, a.config.motion)) return false;
  // From a fast start the stop can run past the target: refuse rather than overrun.
  if (!a.config.soft.contains(plan.min_position()) || !a.config.soft.contains(plan.max_position())) return false;
  a.trajectory = plan;
  a.trajectory_time_s = 0;
  a.state = AxisState::moving;
  a.pursuit_pending = false;
  return true;
}

bool HeadController::start_catch_up(Axis& a, float target_now_rad, float velocity_rad_s) {
  // A saccade to where the target will be when it lands (clamped to the limits), then
  // tracking again.
  const float lead = time_optimal_duration(abs_f(target_now_rad - a.ref.position_rad), a.config.motion);
  const float aim = clamp(target_now_rad + velocity_rad_s * lead, a.config.soft.min_rad, a.config.soft.max_rad);
  if (!start_saccade(a, aim)) return false;
  a.pursuit_pending = true;
  return true;
}

void HeadController::start_controlled_stop(Axis& a) {
  // To rest as fast as the saccade limits allow, from where the reference is now.
  const float v = a.ref.velocity_rad_s;
  const float stop = a.ref.position_rad + v * abs_f(v) / (2.0f * a.config.motion.max_acceleration);
  TrapezoidalTrajectory plan;
  if (plan.plan(a.ref.position_rad, v, clamp(stop, a.config.soft.min_rad, a.config.soft.max_rad), a.config.motion)) {
    a.trajectory = plan;
    a.trajectory_time_s = 0;
    a.state = AxisState::stopping;
  } else {
    a.ref = {a.ref.position_rad, 0, 0};
    a.state = AxisState::holding;
  }
  a.pursuit_pending = false;
}

void HeadController::check_axis_faults(int axis) {
  Axis& a = axes_[axis];
  const float max_torque = a.config.model.max_torque_Nm();
  // Encoder frozen while the loop pushes hard: a broken encoder (or a blocked joint whose
  // encoder reads perfectly still); either way the motor must not keep pushing.
  if (abs_f(a.output.torque_Nm) >= 0.5f * max_torque && a.counts == a.stuck_counts) {
    if (++a.stuck_ticks * 1000u >= config_.encoder_stuck_ms * config_.loop_rate_hz) {
      enter_fault(FaultCode::encoder, axis, a.counts);
      return;
    }
  } else {
    a.stuck_ticks = 0;
    a.stuck_counts = a.counts;
  }
  const float error = a.ref.position_rad - a.observer.position();
  if (abs_f(error) > config_.stall_error_rad) {
    if (++a.stall_ticks * 1000u >= config_.stall_ms * config_.loop_rate_hz) {
      enter_fault(FaultCode::stall, axis, steps_of(error));
      return;
    }
  } else {
    a.stall_ticks = 0;
  }
  const float p = a.observer.position();
  if (p < a.config.soft.min_rad - config_.limit_margin_rad || p > a.config.soft.max_rad + config_.limit_margin_rad) {
    enter_fault(FaultCode::position_limit, axis, steps_of(p));
  }
}

void HeadController::all_motors_off(AxisState state) {
  for (int i = 0; i < kAxisCount; ++i) {
    axes_[i].state = state;
    axes_[i].output = {0, 0, false};
    axes_[i].pursuit_pending = false;
    board_.set_motor(i, false, 0.0f);
  }
}

void HeadController::enter_fault(FaultCode code, int axis, int32_t detail) {
  all_motors_off(AxisState::fault);
  faults_ |= fault_bit(code);
  report(code, axis, detail);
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
    const Axis& a = axes_[i];
    t.position[i] = fx::angle_of_counts(a.config.encoder, a.counts).signed_steps();
    const float error_turns = (a.ref.position_rad - a.observer.position()) / (2.0f * kPi);
    t.following_error[i] = saturate<int16_t>(error_turns * 1048576.0f, -32768.0f, 32767.0f);
    t.velocity[i] = saturate<int16_t>(a.observer.velocity() / (2.0f * kPi) * 4096.0f, -32768.0f, 32767.0f);
    t.effort[i] = saturate<int8_t>(100.0f * a.output.torque_Nm / a.config.model.max_torque_Nm(), -100.0f, 100.0f);
    t.state[i] = static_cast<uint8_t>(a.state);
  }
  t.faults = static_cast<uint16_t>(faults_ | events_);
  events_ = 0;
  const FrameCounters& c = endpoint_.rx_counters();
  const uint32_t errors = c.bad_crc + c.bad_stuffing + c.too_long + c.too_short;
  const uint32_t new_errors = errors - last_rx_errors_;
  last_rx_errors_ = errors;
  t.rx_errors = static_cast<uint8_t>(new_errors > 255 ? 255 : new_errors);
  endpoint_.send(t);
}

// ---- the endpoint's handler ----

void HeadController::identify(Identify& id) {
  id.firmware_build.set("headkit-fw 0.5.0");
  id.board.set(config_.board_name);
  id.axis_count = kAxisCount;
  id.axis_name_0.set(axes_[0].config.name);
  id.axis_name_1.set(axes_[1].config.name);
  id.axis_name_2.set(axes_[2].config.name);
  for (int i = 0; i < kAxisCount; ++i) {
    const AxisConfig& c = axes_[i].config;
    id.joint_min[i] = steps_of(c.soft.min_rad);
    id.joint_max[i] = steps_of(c.soft.max_rad);
    id.counts_per_rev[i] = static_cast<int32_t>(c.encoder.counts_per_turn_num() / c.encoder.gear_den);
  }
  id.loop_rate_hz = config_.loop_rate_hz;
  id.receive_window = 8;
}

void HeadController::stats(Stats& s) {
  s.loop_time_max_ns = tick_ns_max_;
  s.loop_time_mean_ns = tick_ns_count_ ? static_cast<uint32_t>(tick_ns_sum_ / tick_ns_count_) : 0;
  const float load = static_cast<float>(s.loop_time_mean_ns) * 1e-9f / dt_s_ * 1000.0f;
  s.cpu_load_permille = saturate<uint16_t>(load, 0.0f, 1000.0f);
  s.loop_rate_hz = config_.loop_rate_hz;
  s.ticks = tick_count_;
  s.overruns = overruns_;
  tick_ns_sum_ = 0;
  tick_ns_count_ = 0;
  tick_ns_max_ = 0;
}

void HeadController::setpoint(const AxisTargets& t, uint32_t rx_time_us) {
  // The whole setpoint or nothing: a target beyond a soft limit is refused for every axis.
  float target[kAxisCount];
  for (int i = 0; i < kAxisCount; ++i) {
    target[i] = rad_of_steps(t.angle[i]);
    if (enabled(axes_[i]) && !axes_[i].config.soft.contains(target[i])) {
      report(FaultCode::target_rejected, i, t.angle[i]);
      return;
    }
  }
  const bool pursuit = (t.flags & AxisTargets::kHasVelocity) != 0;
  // An apply-at time is 24 bits of MCU time, as frame stamps are: nearest to now.
  const uint32_t t0 = (t.flags & AxisTargets::kHasApplyTime)
                          ? rx_time_us + static_cast<uint32_t>(static_cast<int32_t>((t.apply_at_us - rx_time_us) << 8) >> 8)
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
    Axis& a = axes_[i];
    if (!enabled(a)) continue;
    if (!pursuit) {
      if (!start_saccade(i, target[i])) report(FaultCode::target_rejected, i, t.angle[i]);
      continue;
    }
    const float v = rad_s_of(t.velocity[i]);
    // Acceleration feed-forward from successive streamed velocities.
    const float dt = static_cast<float>(static_cast<int32_t>(t0 - a.track_t0_us)) * 1e-6f;
    const float accel =
        (a.state == AxisState::tracking && dt > 1e-4f && dt < 0.05f) ? (v - a.track_velocity_rad_s) / dt : 0.0f;
    // A velocity that jumps (a new stream) is no acceleration the axis could follow.
    a.track_acceleration_rad_s2 = clamp(accel, -a.config.motion.max_acceleration, a.config.motion.max_acceleration);
    a.track_position_rad = target[i];
    a.track_velocity_rad_s = v;
    a.track_t0_us = t0;
    a.track_rx_us = rx_time_us;
    if (a.state == AxisState::tracking) continue;
    if (a.state == AxisState::moving && a.pursuit_pending) continue;  // the catch-up saccade runs
    const float now_target = target[i] + v * static_cast<float>(static_cast<int32_t>(rx_time_us - t0)) * 1e-6f;
    if (abs_f(now_target - a.ref.position_rad) <= config_.pursuit_capture_rad) {
      a.state = AxisState::tracking;
    } else {
      if (!start_catch_up(a, now_target, v)) {
        report(FaultCode::target_rejected, i, t.angle[i]);
      }
    }
  }
}

void HeadController::setpoint(const FixationTarget& t, uint32_t) {
  // Centre the pixel in that eye: new altitude and that eye's azimuth, by the shared
  // fixed-point code, from where the head is now.
  const int az_axis = t.eye == 0 ? 1 : 2;
  Axis& alt = axes_[0];
  Axis& az = axes_[az_axis];
  if (!enabled(alt) || !enabled(az)) return;
  const fx::Angle alt_now = fx::Angle{static_cast<uint32_t>(steps_of(alt.observer.position()))};
  const fx::Angle az_now = fx::Angle{static_cast<uint32_t>(steps_of(az.observer.position()))};
  fx::Pixel pixel{fx::Pixels::from_raw(t.pixel_x), fx::Pixels::from_raw(t.pixel_y)};
  fx::Angle new_alt, new_az;
  fx::centre_pixel(config_.camera, alt_now, az_now, pixel, new_alt, new_az);
  const float alt_rad = rad_of_steps(new_alt.signed_steps());
  const float az_rad = rad_of_steps(new_az.signed_steps());
  if (!alt.config.soft.contains(alt_rad)) {
    report(FaultCode::target_rejected, 0, new_alt.signed_steps());
    return;
  }
  if (!az.config.soft.contains(az_rad)) {
    report(FaultCode::target_rejected, az_axis, new_az.signed_steps());
    return;
  }
  if (!start_saccade(0, alt_rad)) report(FaultCode::target_rejected, 0, new_alt.signed_steps());
  if (!start_saccade(az_axis, az_rad)) report(FaultCode::target_rejected, az_axis, new_az.signed_steps());
}

NakReason HeadController::command(const SetLimits& m) {
  Axis& a = axes_[m.axis];
  const AxisConfig& factory = config_.axes[m.axis];
  const SoftLimits soft{rad_of_steps(m.min_angle), rad_of_steps(m.max_angle)};
  const MotionLimits motion{rad_s_of(m.max_velocity), rad_s2_of(m.max_acceleration)};
  // Limits can only narrow what the board's configuration allows, and must hold where
  // the axis is going now.
  if (soft.min_rad < factory.soft.min_rad || soft.max_rad > factory.soft.max_rad ||
      motion.max_velocity > factory.motion.max_velocity || motion.max_acceleration > factory.motion.max_acceleration) {
    return NakReason::beyond_limits;
  }
  if (enabled(a) && !soft.contains(a.ref.position_rad)) return NakReason::beyond_limits;
  a.config.soft = soft;
  a.config.motion = motion;
  return NakReason{};
}

NakReason HeadController::command(const SetGains& m) {
  const AxisGains g{of_q16(m.position_kp), of_q16(m.velocity_kp), of_q16(m.velocity_ki), of_q16(m.acceleration_ff),
                    of_q16(m.integrator_limit)};
  if (g.acceleration_ff < 0.0f || g.acceleration_ff > 2.0f) return NakReason::out_of_range;
  axes_[m.axis].config.gains = g;
  axes_[m.axis].controller.set_gains(g);
  return NakReason{};
}

NakReason HeadController::command(const SetTrajectory& m) {
  if (m.max_jerk != 0) return NakReason::out_of_range;  // this build plans trapezoids only
  const MotionLimits motion{rad_s_of(m.max_velocity), rad_s2_of(m.max_acceleration)};
  const AxisConfig& factory = config_.axes[m.axis];
  if (!finite(motion.max_velocity) || motion.max_velocity > factory.motion.max_velocity ||
      motion.max_acceleration > factory.motion.max_acceleration) {
    return NakReason::beyond_limits;
  }
  axes_[m.axis].config.motion = motion;
  return NakReason{};
}

NakReason HeadController::command(const Enable& m) {
  if (board_.estop_input()) return NakReason::faulted;
  for (int i = 0; i < kAxisCount; ++i) {
    if (!(m.axis_mask & (1u << i))) continue;
    Axis& a = axes_[i];
    if (enabled(a)) continue;
    // Hold where the axis is; a fault or e-stop is cleared by this enable.
    a.ref = {a.observer.position(), 0, 0};
    a.controller.reset();
    a.stuck_ticks = a.stall_ticks = 0;
    a.stuck_counts = a.counts;
    a.state = AxisState::holding;
  }
  bool any_faulted = false;
  for (const Axis& a : axes_) any_faulted = any_faulted || a.state == AxisState::fault || a.state == AxisState::estop;
  if (!any_faulted) faults_ &= static_cast<uint16_t>(~kLatchedFaults);
  last_host_us_ = board_.now_us();
  return NakReason{};
}

NakReason HeadController::command(const Disable& m) {
  for (int i = 0; i < kAxisCount; ++i) {
    if (!(m.axis_mask & (1u << i))) continue;
    Axis& a = axes_[i];
    if (a.state == AxisState::fault || a.state == AxisState::estop) continue;  // stays latched
    a.state = AxisState::disabled;
    board_.set_motor(i, false, 0.0f);
  }
  return NakReason{};
}

NakReason HeadController::command(const EStop& m) {
  all_motors_off(AxisState::estop);
  faults_ |= fault_bit(FaultCode::estop);
  report(FaultCode::estop, kAxisCount, m.reason);
  return NakReason{};
}

NakReason HeadController::command(const TelemetryRequest& m) {
  if (m.rate_hz > config_.loop_rate_hz) return NakReason::out_of_range;
  telemetry_period_ticks_ = m.rate_hz == 0 ? 0 : config_.loop_rate_hz / m.rate_hz;
  telemetry_countdown_ = telemetry_period_ticks_;
  return NakReason{};
}

}  // namespace headkit::firmware
