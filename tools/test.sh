#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The whole test suite: install what is missing, then
#   house: every C/C++ file as .clang-format lays it out, every source, script and CMake
#      file with its SPDX licence line (the layers' include rule is a ctest, in 1 and 2);
#   0. the Cortex-M4 cross build first (the QEMU head image the device tests run, the
#      STM32F405 image with its size check, and that image again for 12 and 25 MHz crystals);
#   1. Release build, every GoogleTest suite (the randomised safety property test of the
#      soft limits and stops among them), CLI contract, compile-fail and package tests, the
#      device tests against headkit-sim and the QEMU image (the noisy-link test among them),
#      the STM32F405 image on the emulator (tests/stm32: boot, rules, safety, closed loop);
#   2. the same suite again built with AddressSanitizer + UndefinedBehaviorSanitizer, and the
#      protocol's libFuzzer target for a bounded minute;
#   3. the freestanding parts (shared/, protocol/, firmware/) cross-built for Cortex-M3 and
#      M0+ too, and the Cortex-M4 cost image run under QEMU (tools/m4-cost.sh prints its
#      figures);
#   4. clang-tidy (.clang-tidy) over the release build's translation units of the product
#      (tools/run-clang-tidy.sh --product). Alone, last: run beside the device tests, even
#      at nice 19, it starved the QEMU head of its keepalives (ten of them failed).
# Each stage prints how long it took. Exits non-zero on the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)

stage_name="" stage_start=$SECONDS
stage() {
  [[ -z $stage_name ]] || echo "   ($stage_name: $((SECONDS - stage_start)) s)"
  stage_name=$1 stage_start=$SECONDS
  [[ -z $1 ]] || echo "== $1"
}
bash tools/install-deps.sh

stage "house rules: layout, licence lines"
bash tools/check-format.sh
bash tools/check-spdx.sh

stage "Cortex-M4 cross build (QEMU head image, STM32F405 image)"
cmake --preset arm-cortex-m4 >/dev/null
cmake --build --preset arm-cortex-m4 -j"$jobs" | grep 'stm32f405 image' || true
test -f build/arm-cortex-m4/boards/qemu-an386/headkit_head_qemu.elf
test -f build/arm-cortex-m4/boards/stm32f405/headkit_head_stm32f405.bin
# The same board code for other crystals, for the emulator's clock-tree check.
for mhz in 12 25; do
  cmake --preset arm-cortex-m4 -B "build/arm-cortex-m4-hse$mhz" -DHEADKIT_STM32F405_HSE_HZ="${mhz}000000" >/dev/null
  cmake --build "build/arm-cortex-m4-hse$mhz" -j"$jobs" --target headkit_head_stm32f405 >/dev/null
  echo "  stm32f405 image for a $mhz MHz crystal: built"
done
export HEADKIT_REQUIRE_QEMU=1  # the device tests may not skip the QEMU half here
export HEADKIT_REQUIRE_STM32=1  # nor the emulator tests their images

stage "release build"
cmake --preset release >/dev/null
cmake --build --preset release -j"$jobs" >/dev/null
test -x build/release/tests/stm32/headkit_stm32_emulator_tests ||
  { echo "the STM32F405 emulator tests were not built: Unicorn (libunicorn-dev) missing?"; exit 1; }
test -x build/release/tests/unit/headkit_opencv_tests ||
  { echo "the OpenCV yardstick tests were not built: libopencv-calib3d-dev missing?"; exit 1; }
test -x build/release/tests/vision/headkit_vision_tests ||
  { echo "the vision tests were not built: libopencv-imgproc-dev, -videoio-dev or -imgcodecs-dev missing?"; exit 1; }
test -x build/release/tests/unit/headkit_urdf_tests ||
  { echo "the URDF tests were not built: liburdfdom-dev or liborocos-kdl-dev missing?"; exit 1; }
command -v check_urdf >/dev/null || { echo "check_urdf missing: liburdfdom-tools?"; exit 1; }

stage "release tests"
ctest --preset release -j"$jobs"

# The sanitizers' build leaves out the CLI (glue over the library, run by tests/cli above)
# and the STM32 emulator (its subject, the cross-built image, is not instrumented), and
# its tests the QEMU half of the device tests (the same host code as the simulator half,
# against an uninstrumented image): CMakePresets.json.
stage "ASan + UBSan build"
cmake --preset asan >/dev/null
cmake --build --preset asan -j"$jobs" >/dev/null
stage "ASan + UBSan tests"
ctest --preset asan -j"$jobs"

stage "protocol fuzzing (libFuzzer + ASan + UBSan, 60 s over the committed corpus)"
bash tests/fuzz/run_fuzz.sh 60

stage "Cortex-M3 and M0+ cross builds of the freestanding code"
for cpu in cortex-m3 cortex-m0plus; do
  cmake --preset "arm-$cpu" >/dev/null
  cmake --build --preset "arm-$cpu" -j"$jobs" >/dev/null
  echo "  $cpu: ok"
done
timeout 300 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial stdio -icount shift=0 \
  -semihosting-config enable=on,target=native -kernel build/arm-cortex-m4/tests/bench/m4/headkit_m4_cost.elf |
  tr -d '\r' | grep -q '^cost done$'
echo "  cortex-m4 cost image: ran under QEMU"
tick=$(timeout 300 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial stdio -icount shift=0 \
  -semihosting-config enable=on,target=native -kernel build/arm-cortex-m4/tests/bench/m4/headkit_m4_tick_cost.elf |
  tr -d '\r' | grep '^tick mean')
echo "  control tick: $tick"
# The issue's budget: <= 25 % of a 168 MHz Cortex-M4 at 10 kHz, in instructions.
share=$(echo "$tick" | awk '{print $NF}')
(( share <= 250 )) || { echo "the control tick is over its budget: $share permille"; exit 1; }

stage "clang-tidy over the release build's sources of the product"
bash tools/run-clang-tidy.sh --product build/release
stage ""

echo "all tests passed in $((SECONDS / 60)) min"
