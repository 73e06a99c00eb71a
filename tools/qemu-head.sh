#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# usage: tools/qemu-head.sh [--icount] [--start-deg ALT AZ_LEFT AZ_RIGHT | --seed N] [--flash FILE] [IMAGE.elf]
# Runs the head controller's Cortex-M4 image (boards/qemu-an386, with the plant models
# inside) under qemu-system-arm -M mps2-an386, its UART on a pseudo-terminal. The first
# line printed is `port: /dev/pts/N`, as headkit-sim prints; then it runs until killed.
# Without IMAGE it brings the arm-cortex-m4 preset's image (build/arm-cortex-m4) up to date (an incremental build)
# and runs that.
# Plain, QEMU runs the image in real time. --icount adds -icount shift=0: virtual time then
# counts instructions (1 ns each), so the firmware's loop timing in its stats reads as
# Cortex-M4 instructions (docs/fixed-point.md); but QEMU is slower that way (the image's clock runs
# at ~0.7x real time here), so use it to measure, not to drive the head.
# The head powers up anywhere between its hard stops, as headkit-sim's does: at --start-deg,
# or at a place the image draws from --seed (default: the time; printed), its encoders
# counting from there; each axis is to be homed (headkit home) before it takes a target.
# The place reaches the image through QEMU's -device loader (boards/qemu-an386/head_main.cpp,
# PowerUp, at 0x20000000).
# --flash FILE keeps the head's configuration flash (two 16 KiB sectors) in FILE, as
# headkit-sim's --flash does: created erased if absent, a file of another size refused (the
# head then runs without flash, FILE untouched), every erase and word programmed written
# through at once, so a saved configuration survives a restart (or a kill -9). The image
# reaches the file by ARM semihosting (boards/qemu-an386/semihosted_flash.hpp), enabled
# only then: it gives the image the host's files as this user. What the image says about
# the file (and anything else QEMU prints) comes on this script's stderr.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
icount=()
seed=$(( $(date +%s) & 0x7FFFFFFF ))
start=()
flash=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --icount) icount=(-icount shift=0); shift ;;
    --seed)
      [[ "${2:-}" =~ ^[0-9]+$ ]] || { echo "qemu-head: --seed wants a whole number, got '${2:-}'" >&2; exit 2; }
      seed=$2; shift 2 ;;
    --start-deg)
      [[ $# -ge 4 ]] || { echo "qemu-head: --start-deg wants three angles in degrees" >&2; exit 2; }
      for a in "$2" "$3" "$4"; do
        [[ "$a" =~ ^-?[0-9]+(\.[0-9]+)?$ ]] || { echo "qemu-head: --start-deg wants angles in degrees, got '$a'" >&2; exit 2; }
        start+=("$(awk -v d="$a" 'BEGIN { printf "%d", (d < 0 ? d * 1000 - 0.5 : d * 1000 + 0.5) }')")
      done
      shift 4 ;;
    --flash)
      [[ -n "${2:-}" ]] || { echo "qemu-head: --flash wants a file" >&2; exit 2; }
      # Absolute: QEMU opens it from its own working directory. A comma is doubled in a
      # QEMU option's value; the image takes the rest of its command line as the path.
      path=$(realpath -m -- "$2")
      flash=(-semihosting-config "enable=on,target=native,arg=--flash,arg=${path//,/,,}")
      shift 2 ;;
    *) break ;;
  esac
done
# The power-up block: a magic word, then three int32 (millidegrees, or the seed).
power_up=()
word() { power_up+=(-device "loader,addr=$1,data=$2,data-len=4"); }
if [[ ${#start[@]} -eq 3 ]]; then
  word 0x20000000 0x48505541
  word 0x20000004 "$(( start[0] & 0xFFFFFFFF ))"
  word 0x20000008 "$(( start[1] & 0xFFFFFFFF ))"
  word 0x2000000c "$(( start[2] & 0xFFFFFFFF ))"
  echo "qemu-head: powered up at ${start[*]} millidegrees, to be homed" >&2
else
  word 0x20000000 0x48505553
  word 0x20000004 "$seed"
  echo "qemu-head: powered up at a place drawn from --seed $seed, to be homed" >&2
fi
[[ ${#flash[@]} -eq 0 ]] || word 0x20000010 0x48464C53  # PowerUp::kFlashMagic: the path is on the command line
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
qemu-system-arm -M mps2-an386 -nographic -monitor none -serial pty "${icount[@]}" "${flash[@]}" \
  -kernel "$image" "${power_up[@]}" >"$log" 2>&1 &
qemu=$!
forward=
trap 'kill $qemu $forward 2>/dev/null; wait $qemu 2>/dev/null; rm -f "$log"' EXIT
trap 'exit 0' INT TERM
for _ in $(seq 100); do
  port=$(grep -o '/dev/pts/[0-9]*' "$log" | head -1 || true)
  [[ -n "$port" ]] && break
  kill -0 $qemu 2>/dev/null || { cat "$log" >&2; echo "qemu-head: qemu-system-arm exited" >&2; exit 1; }
  sleep 0.05
done
[[ -n "${port:-}" ]] || { cat "$log" >&2; echo "qemu-head: no pty from qemu-system-arm" >&2; exit 1; }
# QEMU's output from the start (the image's semihosting lines among it) on stderr, as it
# comes, but its pty line (the port, said below); the log is unlinked at once (tail reads it
# by its descriptor, and ends with QEMU), so that nothing is left behind when the script is
# killed outright.
exec 3<"$log"
rm -f "$log"
tail -n +1 -f --pid=$qemu <&3 | grep --line-buffered -v '^char device redirected to /dev/pts/' >&2 &
forward=$!
exec 3<&-
echo "port: $port"
wait $qemu
