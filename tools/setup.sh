#!/usr/bin/env bash
# Set-up and main job in one: install what is missing from Debian, build (Release), and
# run the main job. With no head attached it runs on the simulated head: the kinematics
# demo (from the INIT location fixate points, project them into both eyes, triangulate
# them back), then the servo benchmark against headkit-sim (saccades, pursuit, and the
# control tick's cost from the Cortex-M4 image under QEMU).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)" >/dev/null
# The Cortex-M4 images (the QEMU head the benchmark measures the control tick on).
cmake --preset arm -B build/arm-cortex-m4 -DHEADKIT_ARM_CPU=cortex-m4 >/dev/null
cmake --build build/arm-cortex-m4 -j"$(nproc)" >/dev/null
build/release/tools/headkit/headkit demo "$@"
echo
exec build/release/tools/headkit/headkit bench servo "$@"
