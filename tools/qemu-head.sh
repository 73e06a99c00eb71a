#!/usr/bin/env bash
# usage: tools/qemu-head.sh [IMAGE.elf]
# Runs the head controller's Cortex-M4 image (boards/qemu-an386, with the plant models
# inside) under qemu-system-arm -M mps2-an386, its UART on a pseudo-terminal. The first
# line printed is `port: /dev/pts/N`, as headkit-sim prints; then it runs until killed.
# Without IMAGE it uses (and if needed builds) build/arm-cortex-m4's image.
# -icount shift=0: virtual time counts instructions (1 ns each), so the firmware's loop
# timing in its stats reads as Cortex-M4 instructions (NOTES.md).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
image=${1:-$root/build/arm-cortex-m4/boards/qemu-an386/headkit_head_qemu.elf}
if [[ ! -f "$image" ]]; then
  if [[ $# -gt 0 ]]; then
    echo "qemu-head: no image at $image" >&2
    exit 2
  fi
  echo "qemu-head: building the image (cmake --preset arm -B build/arm-cortex-m4)" >&2
  cmake --preset arm -S "$root" -B "$root/build/arm-cortex-m4" -DHEADKIT_ARM_CPU=cortex-m4 >&2
  cmake --build "$root/build/arm-cortex-m4" --target headkit_head_qemu -j"$(nproc)" >&2
fi
command -v qemu-system-arm >/dev/null || { echo "qemu-head: qemu-system-arm is not installed" >&2; exit 2; }

log=$(mktemp)
qemu-system-arm -M mps2-an386 -nographic -monitor none -serial pty -icount shift=0 \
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
