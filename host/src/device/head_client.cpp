// SPDX-License-Identifier: MIT
#include "headkit/device/head_client.hpp"

#include "headkit/device/config_keys.hpp"
#include "headkit/device/device_text.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <thread>

#include "headkit/protocol/units.hpp"
#include "headkit/shared/head_fixed.hpp"

namespace headkit::device {

using namespace protocol;

int32_t steps_of_deg(double deg) { return protocol::steps_of_deg(deg); }
double deg_of_steps(int32_t steps) { return protocol::deg_of_steps(steps); }

AxisAngles_deg degrees_of(const HeadAngles& a) {
  return {rad_to_deg(a.alt_rad), rad_to_deg(a.az_left_rad), rad_to_deg(a.az_right_rad)};
}
HeadAngles radians_of(const AxisAngles_deg& d) { return {deg_to_rad(d[0]), deg_to_rad(d[1]), deg_to_rad(d[2])}; }
AxisAngles_deg positions_of(const HeadStatus& st) {
  return {st.axes[0].position_deg, st.axes[1].position_deg, st.axes[2].position_deg};
}
AxisAngles_deg positions_of(const protocol::Telemetry& t) {
  return {deg_of_steps(t.position[0]), deg_of_steps(t.position[1]), deg_of_steps(t.position[2])};
}

std::unique_ptr<HeadClient> HeadClient::open(const std::string& port, uint16_t telemetry_hz,
                                             const SessionOptions& options) {
  return std::make_unique<HeadClient>(Session::open(port, options), telemetry_hz);
}

HeadClient::HeadClient(std::unique_ptr<Session> session, uint16_t telemetry_hz)
    : session_(std::move(session)), telemetry_period_us_(1e6 / std::max<uint16_t>(telemetry_hz, 1)) {
  // A head of another schema takes no telemetry request from this host (nothing but
  // identify, ping, stats and stopping): the client opens, and status() says why not.
  if (!session_->schema_matches()) return;
  // The raw pointer: while ~HeadClient resets session_, the I/O thread may still call this.
  Session* const raw_session = session_.get();
  session_->subscribe_telemetry(telemetry_hz, [this, raw_session](const Telemetry& t, double host_time_us) {
    const double received = static_cast<double>(raw_session->host_time_us());
    track_.add(host_time_us, radians_of(positions_of(t)));
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = {host_time_us, received, t};
    ++received_;
    const double lateness_us = received - host_time_us;
    if (!(lateness_us <= worst_lateness_us_)) worst_lateness_us_ = lateness_us;  // also when NaN (none yet)
    if (recording_) recorded_.push_back(latest_);
    fresh_.notify_all();
  });
}

double HeadClient::min_deg(int axis) const { return deg_of_steps(session_->identity().joint_min[axis]); }
double HeadClient::max_deg(int axis) const { return deg_of_steps(session_->identity().joint_max[axis]); }

HeadStatus HeadClient::status_of(const TelemetrySample& s) const {
  const Identify& id = session_->identity();
  HeadStatus st;
  st.firmware = device_text(id.firmware_build);
  st.board = device_text(id.board);
  st.protocol_version = id.protocol_version;
  st.loop_rate_hz = id.loop_rate_hz;
  for (int a = 0; a < kHeadAxes; ++a) {
    AxisStatus& x = st.axes[a];
    x.name = kAxisNames[a];
    x.position_deg = deg_of_steps(s.telemetry.position[a]);
    x.velocity_dps = protocol::dps_of_telemetry_velocity(s.telemetry.velocity[a]);
    x.following_error_deg = protocol::deg_of_following_error(s.telemetry.following_error[a]);
    // NOLINTNEXTLINE(bugprone-signed-char-misuse): int8_t is a signed percentage, not a character
    x.effort_percent = s.telemetry.effort[a];
    x.state = static_cast<AxisState>(s.telemetry.state[a]);
    x.homed = s.telemetry.homed(a);
  }
  for (int c = 0; c < kFaultCodeCount; ++c) {
    if (s.telemetry.faults & (1u << c)) st.faults.push_back(fault_name(static_cast<uint8_t>(c)));
  }
  st.host_time_us = s.host_time_us;
  return st;
}

HeadStatus HeadClient::status() {
  if (!session_->schema_matches()) {
    throw CommandRefused("no status from this head: " + session_->schema_differences(), NakReason::schema_mismatch);
  }
  std::unique_lock<std::mutex> lock(mutex_);
  const uint64_t seen = received_;
  if (!fresh_.wait_for(lock, std::chrono::seconds(1), [&] { return received_ > seen; })) {
    lock.unlock();
    session_->throw_if_lost();  // taken over or gone: say that, not "no telemetry"
    throw DeviceTimeout("no telemetry from the head within 1 s (is it running, and this its port?)");
  }
  return status_of(latest_);
}

namespace {

std::string states_and_faults(const HeadStatus& st) {
  std::ostringstream m;
  for (int a = 0; a < kHeadAxes; ++a) {
    m << (a ? ", " : "") << st.axes[a].name << " " << axis_state_name(static_cast<uint8_t>(st.axes[a].state));
  }
  if (!st.faults.empty()) {
    m << "; faults:";
    for (const auto& f : st.faults) m << " " << f;
  }
  return m.str();
}

// Codes that refuse one target rather than stop an axis: not an axis's fault.
bool event_only(FaultCode c) {
  return c == FaultCode::target_rejected || c == FaultCode::target_late || c == FaultCode::geometry_mismatch;
}

}  // namespace

DeviceFault HeadClient::fault(const std::string& what, const HeadStatus& st) const {
  std::array<AxisFault, kAxes> axes;
  std::vector<FaultCode> head_codes;
  for (int a = 0; a <= kAxes; ++a) {
    const uint16_t reported = session_->reported_fault_bits(a);
    for (int c = 0; c < kFaultCodeCount; ++c) {
      const auto code = static_cast<FaultCode>(c);
      if (event_only(code)) continue;
      if (a < kAxes && (reported & fault_bit(code))) axes[a].codes.push_back(code);
      // The head's flags: what telemetry shows set, and what a report named no axis for.
      const bool flagged = std::find(st.faults.begin(), st.faults.end(), fault_name(static_cast<uint8_t>(c))) !=
                           st.faults.end();
      if (a == kAxes && (flagged || (reported & fault_bit(code)))) head_codes.push_back(code);
    }
    if (a < kAxes) axes[a].state = st.axes[a].state;
  }
  return DeviceFault(what + " (" + states_and_faults(st) + ")", axes, head_codes);
}

HeadStatus HeadClient::wait_for_state(uint8_t axis_mask, std::vector<AxisState> states,
                                      std::chrono::milliseconds timeout, const std::string& what) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const HeadStatus st = status();
    bool reached = true;
    for (int a = 0; a < kHeadAxes; ++a) {
      if (!(axis_mask & (1u << a))) continue;
      reached = reached && std::find(states.begin(), states.end(), st.axes[a].state) != states.end();
    }
    if (reached) return st;
    if (std::chrono::steady_clock::now() >= deadline) {
      throw fault(what + ": the head did not get there within " + std::to_string(timeout.count()) + " ms", st);
    }
  }
}

HeadStatus HeadClient::enable(uint8_t axis_mask) {
  // The head refuses to enable an axis still coming to rest (not_at_rest): right after an
  // e-stop it may be braking yet. Ask again until it is at rest, for up to a second (a
  // stop from the top saccade speed takes well under that).
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(1000);
  for (;;) {
    try {
      session_->enable(axis_mask);
      break;
    } catch (const CommandRefused& e) {
      if (e.reason() != NakReason::not_at_rest || std::chrono::steady_clock::now() > give_up) throw;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  return wait_for_state(axis_mask, {AxisState::holding, AxisState::moving, AxisState::tracking},
                        std::chrono::milliseconds(500), "enable");
}

HeadStatus HeadClient::disable(uint8_t axis_mask) {
  Disable d;
  d.axis_mask = axis_mask;
  session_->command(d);
  return wait_for_state(axis_mask, {AxisState::disabled}, std::chrono::milliseconds(1000), "disable");
}

HeadStatus HeadClient::estop() {
  EStop e;
  e.reason = 1;
  session_->command(e);
  return wait_for_state(kAllAxesMask, {AxisState::estop}, std::chrono::milliseconds(1000), "estop");
}

HeadStatus HeadClient::home(uint8_t axis_mask, std::chrono::milliseconds timeout) {
  const HeadStatus before = status();
  uint8_t disabled = 0;
  for (int a = 0; a < kHeadAxes; ++a) {
    if ((axis_mask & (1u << a)) && before.axes[a].state == AxisState::disabled)
      disabled |= static_cast<uint8_t>(1u << a);
  }
  if (disabled) enable(disabled);
  // The head starts homing only from rest (not_holding otherwise), and an axis just
  // enabled can still be settling its first milliseconds of holding: ask again, for up to
  // half a second (the CI once saw the first ask refused right after an enable).
  std::vector<HomeReport> reports;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  for (;;) {
    try {
      reports = session_->home(axis_mask, timeout);
      break;
    } catch (const CommandRefused& e) {
      if (e.reason() != NakReason::not_holding || std::chrono::steady_clock::now() > give_up) throw;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  std::string failed;
  for (const HomeReport& r : reports) {
    if (r.homed()) continue;
    if (!failed.empty()) failed += "; ";
    failed += std::string(kAxisNames[r.axis]) + ": " +
              (r.fault == 0 ? std::string("stopped (the host went quiet, a disable or a fault elsewhere)")
                            : std::string(fault_name(r.fault))) +
              " while " + homing_step_name(r.step);
  }
  if (!failed.empty()) throw fault("homing failed: " + failed, status());
  // Each axis stops past its mark, then holds there; the telemetry then shows it homed.
  const HeadStatus st = wait_for_state(axis_mask, {AxisState::holding}, std::chrono::milliseconds(1000), "home");
  if (!homed(axis_mask)) throw fault("homing reported done but the head does not report the axes homed", st);
  return st;
}

bool HeadClient::homed(uint8_t axis_mask) {
  const HeadStatus st = status();
  for (int a = 0; a < kHeadAxes; ++a) {
    if ((axis_mask & (1u << a)) && !st.axes[a].homed) return false;
  }
  return true;
}

void HeadClient::confirm_targets_taken() {
  session_->command(Ping{});  // what the firmware said of the target arrives before this ack
  const Session::FaultTally rejected = session_->fault_tally(FaultCode::target_rejected);
  std::lock_guard<std::mutex> lock(mutex_);
  throw_if_geometry_refused();
  if (rejected.count == rejected_seen_) return;
  rejected_seen_ = rejected.count;
  throw CommandRefused("the head refused the target (" + std::to_string(deg_of_steps(rejected.last_detail)) +
                           " deg on an axis): beyond its limits as they stand now, or a path that would pass one",
                       NakReason::beyond_limits);
}

void HeadClient::require_homed(const HeadStatus& st, uint8_t axis_mask) const {
  for (int a = 0; a < kHeadAxes; ++a) {
    if ((axis_mask & (1u << a)) && !st.axes[a].homed) {
      throw fault(st.axes[a].name +
                      " is not homed: its position is unknown until `headkit home` (HeadClient::home); "
                      "nothing was sent",
                  st);
    }
  }
}

void HeadClient::check_target(const AxisAngles_deg& target) const {
  for (int a = 0; a < kHeadAxes; ++a) {
    const double lo = min_deg(a), hi = max_deg(a);
    if (!std::isfinite(target[a]) || target[a] < lo || target[a] > hi) {
      std::ostringstream m;
      m << kAxisNames[a] << " target " << target[a] << " deg is beyond its soft limits [" << lo << ", " << hi
        << "] deg; nothing was sent";
      throw InvalidArgument(m.str());
    }
  }
}

void HeadClient::move_to(const AxisAngles_deg& target) {
  check_target(target);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (received_ > 0) {
      const HeadStatus st = status_of(latest_);
      for (const auto& a : st.axes) {
        if (a.state == AxisState::fault || a.state == AxisState::estop) {
          throw fault("the head is " + std::string(a.state == AxisState::estop ? "e-stopped" : "faulted") +
                          ", which enable clears; nothing was sent",
                      st);
        }
      }
      require_homed(st, kAllAxesMask);
    }
  }
  const uint32_t rejected = session_->fault_tally(FaultCode::target_rejected).count;
  const uint32_t geometry_refused = session_->fault_tally(FaultCode::geometry_mismatch).count;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    rejected_seen_ = rejected;
    geometry_refused_seen_ = geometry_refused;  // a pixel target's refusal is not this move's
  }
  AxisTargets t;
  for (int a = 0; a < kHeadAxes; ++a) t.angle[a] = steps_of_deg(target[a]);
  remember_target(target);
  session_->send_setpoint(t);
}

MoveResult HeadClient::wait_settled(double tolerance_deg, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock<std::mutex> lock(mutex_);
  double start_us = -1, last_outside_us = -1, held_since_us = -1, last_resend_us = -1e18;
  uint64_t seen = received_;
  for (;;) {
    if (!fresh_.wait_until(lock, deadline, [&] { return received_ > seen; })) {
      const HeadStatus st = status_of(latest_);
      std::ostringstream m;
      m << "the head did not settle within " << timeout.count() << " ms:";
      for (int a = 0; a < kHeadAxes; ++a) {
        m << " " << st.axes[a].name << " at " << st.axes[a].position_deg << " deg (target " << target_deg_[a] << ", "
          << axis_state_name(static_cast<uint8_t>(st.axes[a].state)) << ")";
      }
      throw DeviceTimeout(m.str());
    }
    seen = received_;
    throw_if_geometry_refused();
    const TelemetrySample& s = latest_;
    if (s.received_host_us < target_sent_host_us_) continue;  // sent before the target left
    if (s.telemetry.faults & fault_bit(FaultCode::geometry_mismatch)) {
      // The refusal's own report may be lost; the flag rides on the next frame. Never
      // resend such a target as angles: they were computed by a geometry the head has not.
      geometry_.checked = false;
      geometry_refused_seen_ = session_->fault_tally(FaultCode::geometry_mismatch).count;
      throw GeometryMismatch(
          "the head refused the pixel target: its geometry is not the one this host checked "
          "(it changed since; check_geometry compares again)");
    }
    bool inside = true, holding = true, moving = false;
    for (int a = 0; a < kHeadAxes; ++a) {
      const auto state = static_cast<AxisState>(s.telemetry.state[a]);
      if (state == AxisState::fault || state == AxisState::estop) {
        throw fault("the head faulted during the move", status_of(s));
      }
      if (state == AxisState::disabled) {
        throw fault(std::string(kAxisNames[a]) + " is disabled: enable the head before moving it", status_of(s));
      }
      inside = inside && std::fabs(deg_of_steps(s.telemetry.position[a]) - target_deg_[a]) <= tolerance_deg;
      holding = holding && state == AxisState::holding;
      moving = moving || state == AxisState::moving;
    }
    // The move began within the period before the first frame that shows it.
    if (moving && start_us < 0) start_us = s.host_time_us - 0.5 * telemetry_period_us_;
    if (!inside) {
      last_outside_us = s.host_time_us;
      held_since_us = -1;
      // A target is a setpoint: sent once, never retransmitted. A head holding still away
      // from it, its reference where it stands (following error under the tolerance),
      // long after the target left, never took it (the frame was lost or refused on the
      // way): send it again, at most every kTargetResend_us.
      bool has_target = holding && s.received_host_us - target_sent_host_us_ > kTargetResend_us &&
                        s.received_host_us - last_resend_us >= kTargetResend_us;
      for (int a = 0; a < kHeadAxes && has_target; ++a) {
        const double error_deg = deg_of_steps(s.telemetry.following_error[a] * Telemetry::kFollowingErrorStepsPerUnit);
        has_target = std::fabs(error_deg) <= tolerance_deg;
      }
      if (has_target) {
        last_resend_us = s.received_host_us;
        AxisTargets again;
        for (int a = 0; a < kHeadAxes; ++a) again.angle[a] = steps_of_deg(target_deg_[a]);
        lock.unlock();  // the I/O thread takes this lock to hand over telemetry
        session_->send_setpoint(again);
        lock.lock();
        ++targets_resent_;
      }
      continue;
    }
    if (!holding) continue;
    if (held_since_us < 0) held_since_us = s.received_host_us;
    if (s.received_host_us - held_since_us >= 20000.0) {  // held inside for 20 ms: settled
      const double settle_us = (start_us < 0 || last_outside_us < 0)
                                   ? 0.0
                                   : last_outside_us + 0.5 * telemetry_period_us_ - start_us;
      return {status_of(s), std::max(0.0, settle_us) / 1000.0};
    }
  }
}

void HeadClient::remember_target(const AxisAngles_deg& target) {
  // What wait_settled() waits for, and the moment before which telemetry cannot show it.
  std::lock_guard<std::mutex> lock(mutex_);
  target_deg_ = target;
  target_sent_host_us_ = static_cast<double>(session_->host_time_us());
}

void HeadClient::track(const AxisAngles_deg& position, const AxisAngles_deg& velocity_dps, double at_host_us) {
  check_target(position);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (received_ > 0) require_homed(status_of(latest_), kAllAxesMask);
  }
  AxisTargets t;
  t.flags = AxisTargets::kHasVelocity | AxisTargets::kHasApplyTime;
  for (int a = 0; a < kHeadAxes; ++a) {
    t.angle[a] = steps_of_deg(position[a]);
    t.velocity[a] = steps_per_ms_of_dps(velocity_dps[a]);
  }
  t.apply_at_us = static_cast<uint32_t>(static_cast<int64_t>(std::llround(session_->mcu_time_at(at_host_us)))) &
                  protocol::kTimeMask;
  session_->send_setpoint(t);
}

AxisDrive HeadClient::axis_drive(int axis) {
  const protocol::AxisModelReport r = session_->request_axis_model(axis);
  AxisDrive d;
  d.model.inertia_kgm2 = r.inertia_kgm2;
  d.model.torque_per_amp_Nm = r.torque_per_amp_Nm;
  d.model.volts_per_rad_s = r.volts_per_rad_s;
  d.model.resistance_ohm = r.resistance_ohm;
  d.model.supply_V = r.supply_V;
  d.model.current_limit_A = r.current_limit_A;
  d.model.coulomb_friction_Nm = r.coulomb_friction_Nm;
  d.model.viscous_friction_Nms = r.viscous_friction_Nms;
  d.gains.position_kp_per_s = r.position_kp_per_s;
  d.gains.velocity_kp_Nms = r.velocity_kp_Nms;
  d.gains.velocity_ki_Nm_per_rad = r.velocity_ki_Nm_per_rad;
  d.gains.acceleration_ff = r.acceleration_ff;
  d.gains.integrator_limit_Nm = r.integrator_limit_Nm;
  d.board_saccade.max_velocity = r.max_velocity_rad_s;
  d.board_saccade.max_acceleration = r.max_acceleration_rad_s2;
  d.soft_min_rad = r.soft_min_rad;
  d.soft_max_rad = r.soft_max_rad;
  d.motor_sign = r.motor_sign > 0 ? 1 : -1;  // valid(): +1 or -1
  d.encoder_sign = r.encoder_sign > 0 ? 1 : -1;
  d.wiring_confirmed = r.wiring_confirmed != 0;
  return d;
}

double HeadClient::config_get(const std::string& key) {
  const protocol::ConfigKeyInfo& k = config_key_named(key);
  return config_value_of(k, session_->request_config_value(k.id).value);
}

void HeadClient::config_set(const std::string& key, double value) {
  const protocol::ConfigKeyInfo& k = config_key_named(key);
  protocol::ConfigSet m;
  m.key = k.id;
  m.value = config_bits_of(k, value);
  if (is_geometry_key(k)) {
    std::lock_guard<std::mutex> lock(mutex_);
    geometry_.checked = false;  // what look() goes by is to be compared again
  }
  try {
    session_->command(m);
  } catch (const CommandRefused& e) {
    std::ostringstream what;
    what.precision(9);
    what << key << " = " << value << (*k.unit ? " " : "") << k.unit
         << ": the head refused it: " << nak_reason_name(e.reason()) << " ("
         << protocol::nak_name(static_cast<uint8_t>(e.reason())) << ")";
    throw CommandRefused(what.str(), e.reason());
  }
}

std::vector<std::pair<std::string, double>> HeadClient::config_all() {
  std::vector<std::pair<std::string, double>> all;
  for (const protocol::ConfigKeyInfo& k : protocol::kConfigKeyTable.keys) {
    all.emplace_back(config_key_name(k), config_value_of(k, session_->request_config_value(k.id).value));
  }
  return all;
}

template <typename Request>
auto HeadClient::once_every_axis_has_come_to_rest(Request&& request) -> decltype(request()) {
  // The head writes its flash only with every axis disabled and at rest (not_disabled
  // otherwise). An axis disabled a moment ago is disabled but may still be coasting: ask
  // again while every axis reads disabled, for up to a second (an unpowered axis stops
  // within that from the top saccade speed). An axis still enabled is the caller's
  // mistake, refused at once.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(1000);
  for (;;) {
    try {
      return request();
    } catch (const CommandRefused& e) {
      if (e.reason() != NakReason::not_disabled || std::chrono::steady_clock::now() > give_up) throw;
      const HeadStatus st = status();
      const bool all_disabled = std::all_of(st.axes.begin(), st.axes.end(),
                                            [](const AxisStatus& a) { return a.state == AxisState::disabled; });
      if (!all_disabled) throw;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
}

protocol::ConfigSaved HeadClient::config_save() {
  return once_every_axis_has_come_to_rest([this] { return session_->save_config(); });
}

void HeadClient::config_erase() {
  once_every_axis_has_come_to_rest([this] { session_->command(protocol::ConfigErase{}); });
}

protocol::ConfigStatus HeadClient::config_status() { return session_->request_config_status(); }

double HeadClient::take_telemetry_lateness_ms() {
  const double now_us = static_cast<double>(session_->host_time_us());
  std::lock_guard<std::mutex> lock(mutex_);
  double worst_us = worst_lateness_us_;
  worst_lateness_us_ = NAN;
  if (std::isnan(worst_us) && received_ > 0) {
    // None came: the next frame, stamped a period after the last at the latest, is already
    // at least this late. A head or a link that has stalled reads as behind, not unheard.
    const double unheard_us = now_us - (latest_.host_time_us + telemetry_period_us_);
    if (unheard_us > 0) worst_us = unheard_us;
  }
  return worst_us / 1000.0;
}

void HeadClient::start_recording() {
  std::lock_guard<std::mutex> lock(mutex_);
  recorded_.clear();
  recording_ = true;
}

std::vector<TelemetrySample> HeadClient::stop_recording() {
  std::lock_guard<std::mutex> lock(mutex_);
  recording_ = false;
  std::vector<TelemetrySample> out;
  out.swap(recorded_);
  return out;
}

}  // namespace headkit::device
