// What the head reports about itself, named once for the firmware and the host: each
// axis's state (Telemetry::state), the fault flags (Telemetry::faults) and the codes of
// FaultReport events. Values are wire values; never renumber them.
#pragma once

#include <stdint.h>

namespace headkit::protocol {

enum class AxisIndex : uint8_t { alt = 0, az_left = 1, az_right = 2 };
inline constexpr const char* kAxisNames[3] = {"alt", "az_left", "az_right"};

enum class AxisState : uint8_t {
  disabled = 0,  // motor off
  holding = 1,   // at rest on its target
  moving = 2,    // following a saccade trajectory
  tracking = 3,  // following a streamed target (pursuit)
  stopping = 4,  // a controlled stop: decelerating to rest at the board's limit, then
                 // holding (watchdog), disabled (disable), fault or estop
  fault = 5,     // winding shorted (braking), unpowered, until an enable clears the fault
  estop = 6,     // winding shorted (braking), unpowered: emergency stop
};

constexpr const char* axis_state_name(uint8_t s) {
  switch (s) {
    case 0: return "disabled";
    case 1: return "holding";
    case 2: return "moving";
    case 3: return "tracking";
    case 4: return "stopping";
    case 5: return "fault";
    case 6: return "estop";
    default: return "unknown";
  }
}

// Telemetry::faults, one bit each; FaultReport::code is the bit's index.
enum class FaultCode : uint8_t {
  encoder = 0,          // counts stuck while driven hard, or a jump no motor can make
  stall = 1,            // following error beyond its bound for too long
  position_limit = 2,   // the measured position left the soft limits by more than the margin
  target_rejected = 3,  // a target beyond a soft limit was refused (event only)
  watchdog = 4,         // the host went quiet: controlled stop
  estop = 5,            // emergency stop (input or command)
  overrun = 6,          // a control tick ran past its period
  target_late = 7,      // a pursuit target stamped too far from when it arrived was refused (event only)
  oscillation = 8,      // the following error kept swinging across its band: the loop rings
  overspeed = 9,        // an axis ran faster than its loop would ever ask: a runaway
};
inline constexpr int kFaultCodeCount = 10;

constexpr uint16_t fault_bit(FaultCode c) { return static_cast<uint16_t>(1u << static_cast<uint8_t>(c)); }

constexpr const char* fault_name(uint8_t code) {
  switch (code) {
    case 0: return "encoder";
    case 1: return "stall";
    case 2: return "position_limit";
    case 3: return "target_rejected";
    case 4: return "watchdog";
    case 5: return "estop";
    case 6: return "overrun";
    case 7: return "target_late";
    case 8: return "oscillation";
    case 9: return "overspeed";
    default: return "unknown";
  }
}

}  // namespace headkit::protocol
