#!/usr/bin/env bash
# The whole test suite: install what is missing, then
#   1. Release build, every GoogleTest suite, CLI contract, compile-fail and package tests;
#   2. the same suite again built with AddressSanitizer + UndefinedBehaviorSanitizer, and the
#      protocol's libFuzzer target for a bounded minute;
#   3. the freestanding parts (shared/) cross-built for Cortex-M4, M3 and M0+, and the
#      Cortex-M4 cost image run under QEMU (tools/m4-cost.sh prints its figures).
# Exits non-zero on the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
bash tools/install-deps.sh

echo "== release build and tests"
cmake --preset release >/dev/null
cmake --build --preset release -j"$jobs" >/dev/null
ctest --preset release -j"$jobs"

echo "== ASan + UBSan build and tests"
cmake --preset asan >/dev/null
cmake --build --preset asan -j"$jobs" >/dev/null
ctest --preset asan -j"$jobs"

echo "== protocol fuzzing (libFuzzer + ASan + UBSan, 60 s over the committed corpus)"
bash tests/fuzz/run_fuzz.sh "$PWD" build/fuzz 60

echo "== Cortex-M cross builds of the freestanding code"
for cpu in cortex-m4 cortex-m3 cortex-m0plus; do
  cmake --preset arm -B "build/arm-$cpu" -DHEADKIT_ARM_CPU="$cpu" >/dev/null
  cmake --build "build/arm-$cpu" -j"$jobs" >/dev/null
  echo "  $cpu: ok"
done
timeout 300 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial stdio -icount shift=0 \
  -semihosting-config enable=on,target=native -kernel build/arm-cortex-m4/tests/bench/m4/headkit_m4_cost.elf |
  tr -d '\r' | grep -q '^cost done$'
echo "  cortex-m4 cost image: ran under QEMU"

echo "all tests passed"
