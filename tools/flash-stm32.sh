#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# usage: tools/flash-stm32.sh [IMAGE.elf]
# Writes the head controller image to an STM32F405 through an ST-LINK probe, verifies it
# and resets the board: with openocd (Debian: openocd) when installed, else st-flash
# (Debian: stlink-tools) with the .bin beside the .elf. Default image:
# build/arm-cortex-m4/boards/stm32f405/headkit_head_stm32f405.elf (the arm-cortex-m4 preset).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
elf=${1:-$root/build/arm-cortex-m4/boards/stm32f405/headkit_head_stm32f405.elf}
[[ -f "$elf" ]] || { echo "flash-stm32: no image at $elf (build it: cmake --preset arm-cortex-m4 && cmake --build --preset arm-cortex-m4)" >&2; exit 2; }
if command -v openocd >/dev/null; then
  log=$(mktemp)
  trap 'rm -f "$log"' EXIT
  if openocd -f interface/stlink.cfg -f target/stm32f4x.cfg -c "program $elf verify reset exit" >"$log" 2>&1; then
    grep -E "Verified OK|wrote" "$log" || true
    echo "flash-stm32: $elf written, verified, board reset"
    exit 0
  fi
  if grep -qiE "open failed|no device found|unable to find|LIBUSB_ERROR" "$log"; then
    echo "flash-stm32: no ST-LINK probe found (is it plugged in, and may this user use USB? see udev rules of openocd)" >&2
  else
    cat "$log" >&2
    echo "flash-stm32: openocd failed (its output above)" >&2
  fi
  exit 1
fi
if command -v st-flash >/dev/null; then
  bin=${elf%.elf}.bin
  [[ -f "$bin" ]] || arm-none-eabi-objcopy -O binary "$elf" "$bin"
  st-flash --reset write "$bin" 0x08000000 || { echo "flash-stm32: st-flash failed (no probe found?)" >&2; exit 1; }
  exit 0
fi
echo "flash-stm32: neither openocd nor st-flash is installed (apt install openocd, or stlink-tools)" >&2
exit 2
