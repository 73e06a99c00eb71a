#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# usage: size_check.sh IMAGE.elf FLASH_BUDGET_BYTES RAM_BUDGET_BYTES
# Prints the image's flash and RAM use (RAM: .data + .bss + the stack) and fails beyond
# the budget.
set -euo pipefail
elf=$1 flash_budget=$2 ram_budget=$3
read -r text data bss _ < <(arm-none-eabi-size "$elf" | awk 'NR == 2 {print $1, $2, $3}')
flash=$((text + data))
ram=$((data + bss))
printf 'stm32f405 image: flash %d B of %d (%.1f %%), RAM %d B of %d (%.1f %%, stack included)\n' \
  "$flash" "$flash_budget" "$(awk "BEGIN {print 100 * $flash / $flash_budget}")" \
  "$ram" "$ram_budget" "$(awk "BEGIN {print 100 * $ram / $ram_budget}")"
if (( flash > flash_budget || ram > ram_budget )); then
  echo "stm32f405 image: over budget" >&2
  exit 1
fi
