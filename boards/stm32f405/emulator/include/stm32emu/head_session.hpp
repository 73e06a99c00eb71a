// SPDX-License-Identifier: MIT
// Scripted runs of the emulated head that the checks (tests/stm32) and the figures'
// runner (headkit-stm32-emulate) share: booting to the first control tick, a host session
// that enables the axes, homes them and commands a saccade, reaching a state with every
// bridge driven, and one fault-injection trial from such a state.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "stm32emu/host_link.hpp"
#include "stm32emu/machine.hpp"

namespace headkit::stm32emu {

inline constexpr int kTickException = kFirstIrqException + kIrqTim6Dac;
// The boot's longest path: the crystal's bounded wait timing out before the HSI fallback.
inline constexpr double kBootTimeout_s = 0.2;
// A saccade that drives all three axes at once (well inside the soft limits).
inline constexpr double kTestSaccade_deg[3] = {10.0, -8.0, 8.0};

// From reset to the first entry into TIM6's interrupt (within kBootTimeout_s): the
// instructions it took.
std::optional<uint64_t> boot_to_first_tick(Machine& m, RunResult* result = nullptr);

// The host's side: the handshake, each axis's wiring confirmed as the emulated head is
// wired (both signs positive: what `headkit bringup` finds on it), then every axis
// enabled. `why` says what failed.
bool start_session(Machine& m, HostLink& host, std::string* why);
// SetWiring for every axis, motor and encoder +1 (the board boots with its wiring
// unconfirmed and refuses to enable until then).
bool confirm_wiring(HostLink& host);
// Home on the axes of the mask (start_session first), the host's keepalive pinging
// meanwhile as homing is guarded motion, until each has reported or one has failed (within
// kHomeTimeout_s of emulated time), then kHomedStop_s for the seek's stop. True if every
// axis homed; `why` names the axis, step and fault of a failure. The reports are in
// host.homings.
inline constexpr double kHomeTimeout_s = 8.0;
inline constexpr double kHomedStop_s = 0.2;
bool home_all(Machine& m, HostLink& host, std::string* why, uint8_t axis_mask = protocol::kAllAxesMask);
// start_session, then home_all: a head that takes position targets.
bool start_homed_session(Machine& m, HostLink& host, std::string* why);
void send_saccade(HostLink& host, const double (&angles_deg)[3]);
// Runs until every bridge drives its motor (EN high, PWM running).
bool run_until_all_driven(Machine& m, double timeout_s);
// Boots, starts a homed session and commands kTestSaccade_deg until every bridge is driven.
bool drive_all_bridges(Machine& m, HostLink& host, std::string* why);

struct FaultTrial {
  int exception = 0;
  uint64_t injected_at = 0;                      // instruction count
  std::optional<uint64_t> instructions_to_stop;  // until every bridge stopped; nullopt: not within the limit
  uint32_t pc = 0;                               // where the fault hit
};
// From `from` (a snapshot with the bridges driven): `offset` instructions on, the fault;
// then at most `limit` instructions for the bridges to stop.
FaultTrial fault_trial(Machine& m, const Machine::Snapshot& from, int exception, uint64_t offset, uint64_t limit);

}  // namespace headkit::stm32emu
