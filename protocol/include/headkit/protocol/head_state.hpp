// SPDX-License-Identifier: MIT
// What the head reports about itself, named once for the firmware and the host: each
// axis's state (Telemetry::state), the fault flags (Telemetry::faults) and the codes of
// FaultReport events. Each enum is one list of (name, wire value) from which both the
// enum and its name table (enum_table.hpp) are made; the schema hash folds the table in,
// so a renumbered or renamed value is a different schema.
#pragma once

#include <stdint.h>

#include "headkit/protocol/enum_table.hpp"

namespace headkit::protocol {

enum class AxisIndex : uint8_t { alt = 0, az_left = 1, az_right = 2 };
inline constexpr const char* kAxisNames[] = {"alt", "az_left", "az_right"};

#define HEADKIT_AXIS_STATES(X)                                                         \
  X(disabled, 0) /* motor off */                                                       \
  X(holding, 1)  /* at rest on its target */                                           \
  X(moving, 2)   /* following a saccade trajectory */                                  \
  X(tracking, 3) /* following a streamed target (pursuit) */                           \
  X(stopping, 4) /* a controlled stop: decelerating to rest at the board's limit, then \
                    holding (watchdog), disabled (disable), fault or estop */          \
  X(fault, 5)    /* winding shorted (braking), unpowered, until an enable clears it */ \
  X(estop, 6)    /* winding shorted (braking), unpowered: emergency stop */            \
  X(pulse, 7)    /* bring-up: driven open loop (OpenLoopPulse), then braked to rest */ \
  X(homing, 8)   /* finding its zero (Home): seeking at reduced current, then holding */

// Telemetry::faults, one bit each; FaultReport::code is the bit's index.
#define HEADKIT_FAULT_CODES(X)                                                                               \
  X(encoder, 0)              /* counts stuck while driven hard, or a jump no motor can make */               \
  X(stall, 1)                /* following error beyond its bound for too long, or a weak drive */            \
  X(position_limit, 2)       /* the measured position left the soft limits by more than the margin */        \
  X(target_rejected, 3)      /* a target beyond a soft limit was refused (event only) */                     \
  X(watchdog, 4)             /* the host went quiet: controlled stop */                                      \
  X(estop, 5)                /* emergency stop (input or command) */                                         \
  X(overrun, 6)              /* a control tick ran past its period */                                        \
  X(target_late, 7)          /* a pursuit target stamped too far from when it arrived was refused (event) */ \
  X(oscillation, 8)          /* the following error kept swinging across its band: the loop rings */         \
  X(overspeed, 9)            /* an axis ran faster than its loop would ever ask: a runaway */                \
  X(home_switch_missing, 10) /* homing travelled its whole span without the switch changing */               \
  X(unexpected_stop, 11)     /* homing met a stop where its method expects none */                           \
  X(index_missing, 12)       /* homing passed the switch and more than a motor turn without an index */      \
  X(homing_timeout, 13)      /* homing not done in its time; detail: the step it was in */                   \
  X(target_unhomed, 14)      /* a position target for an axis not yet homed was refused (event) */           \
  X(geometry_mismatch, 15)   /* a pixel target sent for another geometry than the head's was refused (event) */

// Why the controller last started: the MCU's reset flags, read once at boot and cleared
// (Stats::reset_cause). Where several flags are set, the board reports the most telling
// (a watchdog before the pin it pulls, a brown-out before the power-on it implies).
#define HEADKIT_RESET_CAUSES(X)                                                       \
  X(unknown, 0)              /* the board cannot tell (the simulators) */             \
  X(power_on, 1)             /* the supply came up */                                 \
  X(pin, 2)                  /* the reset pin (NRST): a button, a debug probe */      \
  X(brown_out, 3)            /* the supply fell below the brown-out threshold */      \
  X(software, 4)             /* the firmware asked for it (a restart, an update) */   \
  X(independent_watchdog, 5) /* the firmware stopped feeding the watchdog: it hung */ \
  X(window_watchdog, 6)      /* the window watchdog (fed too early or too late) */    \
  X(low_power, 7)            /* an illegal entry to a low-power mode */

// How a bring-up pulse (OpenLoopPulse) ended (PulseReport::ended).
#define HEADKIT_PULSE_ENDINGS(X)                                                         \
  X(completed, 0)    /* ran its whole duration */                                        \
  X(travel_limit, 1) /* the axis moved as far as the pulse allowed: cut short, braked */ \
  X(soft_limit, 2)   /* the axis reached a soft limit: cut short, braked */              \
  X(stopped, 3)      /* an e-stop or a disable cut it short */

enum class AxisState : uint8_t { HEADKIT_AXIS_STATES(HEADKIT_ENUM_VALUE) };
inline constexpr EnumName kAxisStateNames[] = {HEADKIT_AXIS_STATES(HEADKIT_ENUM_NAME)};
static_assert(dense_from(kAxisStateNames, 0), "axis states are 0, 1, 2, ... on the wire");
constexpr const char* axis_state_name(uint8_t s) { return name_in(kAxisStateNames, s); }

enum class FaultCode : uint8_t { HEADKIT_FAULT_CODES(HEADKIT_ENUM_VALUE) };
inline constexpr EnumName kFaultCodeNames[] = {HEADKIT_FAULT_CODES(HEADKIT_ENUM_NAME)};
inline constexpr int kFaultCodeCount = sizeof kFaultCodeNames / sizeof kFaultCodeNames[0];
static_assert(dense_from(kFaultCodeNames, 0), "fault codes are bit indices 0, 1, 2, ...");
static_assert(kFaultCodeCount <= 16, "Telemetry::faults has a bit per fault code");
constexpr uint16_t fault_bit(FaultCode c) { return static_cast<uint16_t>(1u << static_cast<uint8_t>(c)); }
constexpr const char* fault_name(uint8_t code) { return name_in(kFaultCodeNames, code); }

enum class ResetCause : uint8_t { HEADKIT_RESET_CAUSES(HEADKIT_ENUM_VALUE) };
inline constexpr EnumName kResetCauseNames[] = {HEADKIT_RESET_CAUSES(HEADKIT_ENUM_NAME)};
inline constexpr uint8_t kResetCauseCount = sizeof kResetCauseNames / sizeof kResetCauseNames[0];
static_assert(dense_from(kResetCauseNames, 0), "reset causes are 0, 1, 2, ... on the wire");
constexpr const char* reset_cause_name(uint8_t c) { return name_in(kResetCauseNames, c); }

// The steps of homing (HomeReport::step, the homing_timeout fault's detail).
#define HEADKIT_HOMING_STEPS(X)                                                      \
  X(off_switch, 0) /* on the switch at the start: moving off it, the negative way */ \
  X(to_switch, 1)  /* seeking the switch's edge, the positive way */                 \
  X(to_index, 2)   /* past the edge: seeking the next index */                       \
  X(to_stop, 3)    /* seeking the negative hard stop at reduced current */           \
  X(off_stop, 4)   /* backing off the hard stop */                                   \
  X(done, 5)       /* homed: zero set */

enum class PulseEnding : uint8_t { HEADKIT_PULSE_ENDINGS(HEADKIT_ENUM_VALUE) };
inline constexpr EnumName kPulseEndingNames[] = {HEADKIT_PULSE_ENDINGS(HEADKIT_ENUM_NAME)};
inline constexpr uint8_t kPulseEndingCount = sizeof kPulseEndingNames / sizeof kPulseEndingNames[0];
static_assert(dense_from(kPulseEndingNames, 0), "pulse endings are 0, 1, 2, ... on the wire");
constexpr const char* pulse_ending_name(uint8_t e) { return name_in(kPulseEndingNames, e); }

enum class HomingStep : uint8_t { HEADKIT_HOMING_STEPS(HEADKIT_ENUM_VALUE) };
inline constexpr EnumName kHomingStepNames[] = {HEADKIT_HOMING_STEPS(HEADKIT_ENUM_NAME)};
inline constexpr uint8_t kHomingStepCount = sizeof kHomingStepNames / sizeof kHomingStepNames[0];
static_assert(dense_from(kHomingStepNames, 0), "homing steps are 0, 1, 2, ... on the wire");
constexpr const char* homing_step_name(uint8_t s) { return name_in(kHomingStepNames, s); }

}  // namespace headkit::protocol
