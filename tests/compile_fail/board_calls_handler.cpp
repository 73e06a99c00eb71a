// SPDX-License-Identifier: MIT
// Compiled once per HEADKIT_CASE. Case 0 is the control and must compile: a board feeds
// bytes and ticks. Case 1 calls a protocol handler directly, which would skip the
// endpoint's session and schema checks, and must be rejected (it is private).
#include "headkit/firmware/head_controller.hpp"

namespace {
struct NullBoard final : headkit::firmware::Board {
  uint32_t now_us() override { return 0; }
  uint32_t profile_ns() override { return 0; }
  int32_t encoder_counts(int) override { return 0; }
  void set_bridge(int, headkit::firmware::Bridge, float) override {}
  void serial_write(const uint8_t*, size_t) override {}
  void kick_watchdog() override {}
  bool estop_input() override { return false; }
};
}  // namespace

int main() {
  static NullBoard board;
  static headkit::firmware::HeadController core(board, headkit::firmware::default_head_config("compile-fail"));
#if HEADKIT_CASE == 0
  core.on_byte(0);
  core.tick();
  return 0;
#elif HEADKIT_CASE == 1
  headkit::protocol::Enable all;
  all.axis_mask = headkit::protocol::kAllAxesMask;
  return static_cast<int>(core.command(all));
#endif
}
