// SPDX-License-Identifier: MIT
// The head controller on an STM32F405 (168 MHz Cortex-M4F):
//   TIM1 CH1-3 (PA8, PA9, PA10): 20 kHz PWM for the three H-bridges (alt, az_left,
//     az_right), direction on PB0-PB2, bridge enable on PB12-PB14; the bridges are
//     sign-magnitude with slow decay: enabled with the PWM low, both low-side switches
//     conduct (the winding shorted: Bridge::brake); disabled, every switch is open
//     (Bridge::off, coasting);
//   TIM2 (PA0/PA1), TIM3 (PA6/PA7), TIM4 (PB6/PB7): the quadrature encoders, x4;
//   USART2 (PA2 TX, PA3 RX) at 921600 baud, both ways by DMA1 (stream 5 RX circular,
//     stream 6 TX from a ring);
//   TIM6: the 10 kHz control tick; the independent watchdog: 50 ms;
//   PC13: the e-stop input (active low, pulled up); DWT's cycle counter times the tick.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "headkit/firmware/board.hpp"

namespace headkit::stm32 {

class HeadBoard final : public firmware::Board {
 public:
  void init(uint32_t loop_rate_hz);

  // The tick interrupt's count, and the control time it implies.
  uint32_t periods() const;
  void set_control_time(uint32_t us) { control_time_us_ = us; }
  // Bytes the RX DMA has written since the last call.
  size_t receive(uint8_t* out, size_t capacity);

  uint32_t now_us() override { return control_time_us_; }
  uint32_t profile_ns() override;
  int32_t encoder_counts(int axis) override;
  void set_bridge(int axis, firmware::Bridge mode, float duty) override;
  void serial_write(const uint8_t* bytes, size_t size) override;
  size_t serial_tx_backlog() override { return tx_head_ - tx_tail_; }  // in flight counts too
  void kick_watchdog() override;
  bool estop_input() override;

 private:
  void start_tx();
  uint32_t control_time_us_ = 0;
  uint16_t last_raw_[3] = {};
  int32_t counts_[3] = {};
  size_t rx_read_ = 0;
  uint32_t tx_head_ = 0, tx_tail_ = 0, tx_in_flight_ = 0, tx_dropped_ = 0;
};

}  // namespace headkit::stm32
