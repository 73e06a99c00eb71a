// SPDX-License-Identifier: MIT
// The head controller firmware for the STM32F405 board: the control core on the real
// peripherals. The tick interrupt only counts; the main loop takes what the UART's DMA
// received, runs each due control tick, and sleeps until the next interrupt.
#include "head_board.hpp"
#include "headkit/firmware/head_controller.hpp"

int main() {
  using namespace headkit;
  static stm32::HeadBoard board;
  // The encoders are incremental: the image boots unhomed and refuses position targets
  // until a Home command has found each axis's switch edge and index (docs/servo.md,
  // "Homing"; the inputs in docs/stm32f405.md, "Homing inputs").
  firmware::HeadConfig config = firmware::default_head_config("stm32f405");
  // A board nobody has brought up: until `headkit bringup` confirms each axis's motor and
  // encoder direction, no loop closes (enable: wiring_unconfirmed); a saved configuration
  // holding the confirmed directions (config save after bringup) overrides this at boot.
  for (firmware::AxisConfig& axis : config.axes) axis.wiring_confirmed = false;
  board.init();
  static firmware::HeadController core(board, config);
  // The rate the core runs at: the saved loop rate, if a record holds one.
  const uint32_t loop_rate_hz = core.config().loop_rate_hz;
  board.start_ticks(loop_rate_hz);
  constexpr uint64_t kUsPerSecond = 1000000u;
  uint32_t done = board.periods();
  uint64_t ticks_run = done;
  uint8_t bytes[64];
  for (;;) {
    // At most one ring's worth of bytes between ticks, however fast they come.
    for (size_t taken = 0, n; taken < stm32::HostLink::kRxSize && (n = board.receive(bytes, sizeof bytes)) != 0;
         taken += n) {
      for (size_t i = 0; i < n; ++i) core.on_byte(bytes[i]);
    }
    if (board.periods() == done) {
      board.sleep_unless_ticked(done);
      continue;
    }
    ++done;
    ++ticks_run;
    // Exact for a rate that does not divide 1 MHz (7 kHz: 142.857 us a tick), where a
    // whole-us period would run the control clock 0.6 % slow; from a 64-bit count, so the
    // 32-bit us clock wraps as one clock (never a jump when a 32-bit tick count would).
    board.set_control_time(static_cast<uint32_t>(ticks_run * kUsPerSecond / loop_rate_hz));
    board.set_busy_pin(true);
    core.tick();
    board.set_busy_pin(false);
  }
}
