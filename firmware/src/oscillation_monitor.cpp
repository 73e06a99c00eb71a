// SPDX-License-Identifier: MIT
#include "headkit/firmware/oscillation_monitor.hpp"

namespace headkit::firmware {

bool OscillationMonitor::update(float error_rad) {
  if (count_ > 0 && ++ticks_since_first_ > window_ticks_) {
    // The window ran out: start counting again from the side the error is on now.
    count_ = 0;
    ticks_since_first_ = 0;
  }
  const int side = error_rad > threshold_ ? 1 : (error_rad < -threshold_ ? -1 : 0);
  if (side == 0 || side == side_) return false;
  if (side_ != 0) {
    if (count_ == 0) ticks_since_first_ = 0;
    ++count_;
  }
  side_ = side;
  return count_ >= half_cycles_;
}

}  // namespace headkit::firmware
