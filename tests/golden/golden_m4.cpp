// SPDX-License-Identifier: MIT
// ARM side of the golden-vector check, run under qemu-system-arm (mps2-an386): recomputes
// every stream with the cross-compiled shared/ code and compares it with the host's.
#include "board.hpp"
#include "golden_suite.hpp"

namespace {
#include "golden_expected.inc"
headkit::golden::Stream g_streams[headkit::golden::kStreams];
}  // namespace

int main() {
  using namespace headkit;
  board::uart_write("golden: Cortex-M4 against the host build\r\n");
  golden::run_suite(g_streams, kGoldenCases);
  int failures = 0;
  for (int s = 0; s < golden::kStreams; ++s) {
    const golden::Stream& got = g_streams[s];
    const GoldenExpected& want = kGoldenExpected[s];
    int first_diff = -1;
    for (int i = 0; i < golden::kKeptWords && first_diff < 0; ++i) {
      if (got.first[i] != want.first[i]) first_diff = i;
    }
    const bool ok = first_diff < 0 && got.hash == want.hash && got.words == want.words && got.cases == want.cases;
    failures += ok ? 0 : 1;
    board::uart_write(ok ? "golden ok   " : "golden FAIL ");
    board::uart_write(got.name);
    board::uart_write(" cases ");
    board::uart_write_dec(got.cases);
    board::uart_write(" hash ");
    board::uart_write_hex(got.hash, 16);
    if (!ok) {
      board::uart_write(" expected ");
      board::uart_write_hex(want.hash, 16);
      if (first_diff >= 0) {
        board::uart_write(" first differing word ");
        board::uart_write_dec(first_diff);
      }
    }
    board::uart_write("\r\n");
  }
  board::uart_write(failures == 0 ? "GOLDEN PASS\r\n" : "GOLDEN FAIL\r\n");
  return failures == 0 ? 0 : 1;
}
