// SPDX-License-Identifier: MIT
// For the device tests' timing bounds: how much control time a board skipped.
#pragma once

#include "headkit/device/head_client.hpp"

namespace headkit::device {

// The control time the board skipped between two readings (ms): its clock's advance less
// the ticks it ran. The QEMU head skips what its emulator, starved of host CPU, could not
// run (its plants paused meanwhile); then a time read off its stamps is not the head's
// (a settle of 200 ms, once, beside three busy loops). 0 on a board that never pauses.
struct BoardClockReading {
  uint32_t ticks;
  double mcu_us;
};
inline BoardClockReading read_board_clock(HeadClient& head) {
  const protocol::Stats s = head.session().request_stats();
  return {s.ticks, head.session().mcu_time_at(static_cast<double>(head.session().host_time_us()))};
}
inline double skipped_ms(HeadClient& head, const BoardClockReading& from) {
  const BoardClockReading to = read_board_clock(head);
  const double ran_us = static_cast<double>(to.ticks - from.ticks) * 1e6 / head.status().loop_rate_hz;
  return (to.mcu_us - from.mcu_us - ran_us) / 1e3;
}
inline constexpr double kSkippedTolerance_ms = 5;  // the stats' round trip and the clock sync's error

}  // namespace headkit::device
