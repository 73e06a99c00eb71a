// SPDX-License-Identifier: MIT
#include "stm32emu/head_session.hpp"

#include <algorithm>

#include "headkit/protocol/head_state.hpp"
#include "headkit/protocol/units.hpp"

namespace headkit::stm32emu {

std::optional<uint64_t> boot_to_first_tick(Machine& m, RunResult* result) {
  const RunResult r = m.run_until([&] { return m.first_entry(kTickException).has_value(); }, kBootTimeout_s);
  if (result != nullptr) *result = r;
  const auto first = m.first_entry(kTickException);
  if (!first) return std::nullopt;
  return first->instruction;
}

bool confirm_wiring(HostLink& host) {
  for (int a = 0; a < kAxes; ++a) {
    protocol::SetWiring w;
    w.axis = static_cast<uint8_t>(a);
    w.motor_sign = 1;
    w.encoder_sign = 1;
    if (!host.call(w)) return false;
  }
  return true;
}

bool start_session(Machine& m, HostLink& host, std::string* why) {
  RunResult r;
  if (!boot_to_first_tick(m, &r)) {
    if (why != nullptr) *why = "no control tick within 0.2 s of reset: " + (r.ok() ? std::string("none") : r.error);
    return false;
  }
  if (!host.handshake()) {
    if (why != nullptr) *why = "the identify request went unanswered";
    return false;
  }
  if (!confirm_wiring(host)) {
    if (why != nullptr) *why = "set_wiring was not acknowledged";
    return false;
  }
  protocol::Enable e;
  e.axis_mask = protocol::kAllAxesMask;
  if (!host.call(e)) {
    if (why != nullptr) *why = "enable was not acknowledged";
    return false;
  }
  return true;
}

bool home_all(Machine& m, HostLink& host, std::string* why, uint8_t axis_mask) {
  protocol::Home h;
  h.axis_mask = axis_mask;
  host.homings.clear();
  if (!host.call(h)) {
    if (why != nullptr) *why = "home was not acknowledged";
    return false;
  }
  constexpr double kKeepalive_s = 0.1;  // the host's keepalive (the firmware's watchdog: 250 ms)
  const auto expected = static_cast<size_t>(__builtin_popcount(axis_mask));
  const auto all_reported = [&] {
    host.poll();
    const bool failed = std::any_of(host.homings.begin(), host.homings.end(),
                                    [](const protocol::HomeReport& r) { return !r.homed(); });
    return failed || host.homings.size() >= expected;
  };
  for (double waited = 0; waited < kHomeTimeout_s && !all_reported(); waited += kKeepalive_s) {
    host.send_command(protocol::Ping{});
    const RunResult r = m.run_until(all_reported, kKeepalive_s);
    if (!r.ok()) {
      if (why != nullptr) *why = "while homing: " + r.error;
      return false;
    }
  }
  if (!all_reported()) {
    if (why != nullptr) *why = "not every axis reported its homing within " + std::to_string(kHomeTimeout_s) + " s";
    return false;
  }
  for (const protocol::HomeReport& r : host.homings) {
    if (r.homed()) continue;
    if (why != nullptr) {
      *why = "axis " + std::to_string(r.axis) + " failed to home in step " + protocol::homing_step_name(r.step) + ": " +
             protocol::fault_name(r.fault);
    }
    return false;
  }
  const RunResult r = m.run_for(kHomedStop_s);
  if (!r.ok() && why != nullptr) *why = "after homing: " + r.error;
  return r.ok();
}

bool start_homed_session(Machine& m, HostLink& host, std::string* why) {
  return start_session(m, host, why) && home_all(m, host, why);
}

void send_saccade(HostLink& host, const double (&angles_deg)[3]) {
  protocol::AxisTargets t;
  for (int a = 0; a < kAxes; ++a) t.angle[a] = protocol::steps_of_deg(angles_deg[a]);
  host.send_setpoint(t);
}

bool run_until_all_driven(Machine& m, double timeout_s) {
  const auto all_driven = [&] {
    for (int a = 0; a < kAxes; ++a) {
      if (m.wiring().bridge(a).mode != drive::Bridge::drive) return false;
    }
    return true;
  };
  const RunResult r = m.run_until(all_driven, timeout_s);
  return r.ok() && all_driven();
}

bool drive_all_bridges(Machine& m, HostLink& host, std::string* why) {
  if (!start_homed_session(m, host, why)) return false;
  send_saccade(host, kTestSaccade_deg);
  constexpr double kDriveTimeout_s = 0.02;
  if (!run_until_all_driven(m, kDriveTimeout_s)) {
    if (why != nullptr) *why = "the saccade did not drive all three bridges within 20 ms";
    return false;
  }
  return true;
}

FaultTrial fault_trial(Machine& m, const Machine::Snapshot& from, int exception, uint64_t offset, uint64_t limit) {
  m.restore(from);
  FaultTrial t;
  t.exception = exception;
  m.run_instructions(offset);
  t.injected_at = m.instructions();
  t.pc = m.pc();
  const size_t stops_before = m.wiring().stop_events().size();
  m.inject_fault(exception);
  m.run_instructions_until([&] { return m.wiring().bridges_stopped(); }, limit);
  const auto& stops = m.wiring().stop_events();
  for (size_t i = stops_before; i < stops.size(); ++i) {
    if (stops[i].stopped) {
      t.instructions_to_stop = stops[i].at.instruction - t.injected_at;
      break;
    }
  }
  return t;
}

}  // namespace headkit::stm32emu
