// SPDX-License-Identifier: MIT
// Watches one axis's following error for the signature of an unstable loop: the error
// swinging from beyond +threshold to beyond -threshold and back, `half_cycles` times
// within `window_ticks`. A saccade's overshoot swings once or twice; a loop ringing or
// limit-cycling (gains that do not suit the mechanics, a loose coupling) keeps swinging.
// Called once per control tick; freestanding, no allocation.
#pragma once

#include <stdint.h>

namespace headkit::firmware {

class OscillationMonitor {
 public:
  void configure(float threshold_rad, uint32_t half_cycles, uint32_t window_ticks) {
    threshold_ = threshold_rad;
    half_cycles_ = half_cycles;
    window_ticks_ = window_ticks;
    reset();
  }
  void reset() {
    side_ = 0;
    count_ = 0;
    ticks_since_first_ = 0;
  }
  // True once the error has swung across the band half_cycles times within the window.
  bool update(float error_rad);

 private:
  float threshold_ = 0;
  uint32_t half_cycles_ = 0, window_ticks_ = 0;
  int side_ = 0;  // which side of the band the error was last beyond: -1, 0 (not yet), +1
  uint32_t count_ = 0, ticks_since_first_ = 0;
};

}  // namespace headkit::firmware
