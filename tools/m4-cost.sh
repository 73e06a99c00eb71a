#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Cost of the shared fixed-point code on a Cortex-M4: code size per function and in all,
# and instructions per call under qemu-system-arm -icount shift=0 (one instruction = one
# virtual ns; repeatable to the instruction), beside single-precision float on the FPU.
# On a real Cortex-M4 cycles run about 1.2-1.5x instructions (docs/fixed-point.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake --preset arm-cortex-m4 >/dev/null
cmake --build --preset arm-cortex-m4 -j"$(nproc)" >/dev/null
cmake --build --preset arm-cortex-m4 --target size_report
echo "== instructions per call (mps2-an386, -icount shift=0, mean of 20000 calls less loop overhead)"
timeout 300 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial stdio -icount shift=0 \
  -semihosting-config enable=on,target=native -kernel build/arm-cortex-m4/tests/bench/m4/headkit_m4_cost.elf |
  tr -d '\r' | awk '$1 == "cost" && $2 != "done" { printf "  %-22s %6d\n", $2, $3 }'
echo "== the firmware's control tick, three axes (saccades then pursuit, telemetry at 1 kHz; 20000 ticks)"
timeout 300 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial stdio -icount shift=0 \
  -semihosting-config enable=on,target=native -kernel build/arm-cortex-m4/tests/bench/m4/headkit_m4_tick_cost.elf |
  tr -d '\r' | grep '^tick mean'
