#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Set-up and main job in one: install what is missing from Debian, build (Release), and
# run the main job, `headkit session`: a vision-style session on the head (with no head
# attached, the Cortex-M4 image under QEMU, or headkit-sim where QEMU is missing): fixate
# a sequence of LAB points, hold a point while the simulated PUMA sways the head at up to
# 100 deg/s and 500 mm/s (with and without the gaze-Jacobian feed-forward), triangulate
# the points back. Arguments go to `headkit session` (--port P for a real head, --json).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)" >/dev/null
# The Cortex-M4 images (the QEMU head the session runs on).
cmake --preset arm-cortex-m4 >/dev/null
cmake --build --preset arm-cortex-m4 -j"$(nproc)" >/dev/null
exec build/release/tools/headkit/headkit session "$@"
