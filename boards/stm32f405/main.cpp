// SPDX-License-Identifier: MIT
// The head controller firmware for the STM32F405 board: the control core on the real
// peripherals. The tick interrupt only counts; the main loop takes what the UART's DMA
// received, runs each due control tick, and sleeps until the next interrupt.
#include "head_board.hpp"
#include "headkit/firmware/head_controller.hpp"

int main() {
  using namespace headkit;
  static stm32::HeadBoard board;
  const firmware::HeadConfig config = firmware::default_head_config("stm32f405");
  board.init(config.loop_rate_hz);
  static firmware::HeadController core(board, config);
  const uint32_t period_us = 1000000u / config.loop_rate_hz;
  uint32_t done = board.periods();
  uint8_t bytes[64];
  for (;;) {
    for (size_t n; (n = board.receive(bytes, sizeof bytes)) != 0;) {
      for (size_t i = 0; i < n; ++i) core.on_byte(bytes[i]);
    }
    if (board.periods() == done) {
      __asm__ volatile("wfi");
      continue;
    }
    ++done;
    board.set_control_time(done * period_us);
    core.tick();
  }
}
