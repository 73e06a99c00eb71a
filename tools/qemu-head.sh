#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# usage: tools/qemu-head.sh [--icount] [IMAGE.elf]
# Runs the head controller's Cortex-M4 image (boards/qemu-an386, with the plant models
# inside) under qemu-system-arm -M mps2-an386, its UART on a pseudo-terminal. The first
# line printed is `port: /dev/pts/N`, as headkit-sim prints; then it runs until killed.
# Without IMAGE it brings the arm-cortex-m4 preset's image (build/arm-cortex-m4) up to date (an incremental build)
# and runs that.
# Plain, QEMU runs the image in real time. --icount adds -icount shift=0: virtual time then
# counts instructions (1 ns each), so the firmware's loop timing in its stats reads as
# Cortex-M4 instructions (docs/fixed-point.md); but QEMU is slower that way (the image's clock runs
# at ~0.7x real time here), so use it to measure, not to drive the head.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
icount=()
if [[ "${1:-}" == "--icount" ]]; then
  icount=(-icount shift=0)
  shift
fi
image=${1:-$root/build/arm-cortex-m4/boards/qemu-an386/headkit_head_qemu.elf}
if [[ $# -gt 0 ]]; then
  [[ -f "$image" ]] || { echo "qemu-head: no image at $image" >&2; exit 2; }
else
  if [[ ! -f "$root/build/arm-cortex-m4/CMakeCache.txt" ]]; then
    (cd "$root" && cmake --preset arm-cortex-m4 >&2)
  fi
  (cd "$root" && cmake --build --preset arm-cortex-m4 --target headkit_head_qemu -j"$(nproc)" >/dev/null) ||
    { echo "qemu-head: building the image failed (cmake --build --preset arm-cortex-m4)" >&2; exit 1; }
fi
command -v qemu-system-arm >/dev/null || { echo "qemu-head: qemu-system-arm is not installed" >&2; exit 2; }

log=$(mktemp)
qemu-system-arm -M mps2-an386 -nographic -monitor none -serial pty "${icount[@]}" \
  -kernel "$image" >"$log" 2>&1 &
qemu=$!
trap 'kill $qemu 2>/dev/null; wait $qemu 2>/dev/null; rm -f "$log"' EXIT
trap 'exit 0' INT TERM
for _ in $(seq 100); do
  port=$(grep -o '/dev/pts/[0-9]*' "$log" | head -1 || true)
  [[ -n "$port" ]] && break
  kill -0 $qemu 2>/dev/null || { cat "$log" >&2; echo "qemu-head: qemu-system-arm exited" >&2; exit 1; }
  sleep 0.05
done
[[ -n "${port:-}" ]] || { cat "$log" >&2; echo "qemu-head: no pty from qemu-system-arm" >&2; exit 1; }
echo "port: $port"
wait $qemu
