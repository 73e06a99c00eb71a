#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# usage: run_golden_qemu.sh HEADKIT_GOLDEN_GEN SOURCE_DIR WORK_DIR [--corrupt]
# Generates the golden header on the host, cross-builds the Cortex-M4 image with it, checks
# the freestanding library links nothing but libgcc helpers, and runs the image under QEMU.
# With --corrupt one expected word is changed first, and the run must then fail: the check
# can tell a difference.
set -euo pipefail
gen=$1 src=$2 work=$3 corrupt=${4:-}
mkdir -p "$work"
"$gen" "$work/golden_expected.inc" 20000
if [[ "$corrupt" == "--corrupt" ]]; then
  # The first kept word of the fixate stream (its first target's x) becomes 0xdeadbeef.
  sed -i '/{"fixate"/ s/{0x[0-9a-f]*u/{0xdeadbeefu/' "$work/golden_expected.inc"
  grep -q '{"fixate".*{0xdeadbeefu' "$work/golden_expected.inc"
fi
# The arm-golden preset (CMakePresets.json): the Cortex-M4 build, in $work/build, with the
# header just written.
work=$(cd "$work" && pwd)
(cd "$src" && HEADKIT_GOLDEN_WORK="$work" cmake --preset arm-golden >"$work/configure.log" &&
  HEADKIT_GOLDEN_WORK="$work" cmake --build --preset arm-golden -j2 >"$work/build.log")

# shared/ must need nothing from a C library, libm or an OS: only compiler helpers.
undefined=$(arm-none-eabi-nm -u "$work/build/shared/libheadkit_shared.a" | awk 'NF == 2 {print $2}' | sort -u |
            grep -v '^__aeabi_' || true)
if [[ -n "$undefined" ]]; then
  echo "shared/ references symbols beyond libgcc's helpers: $undefined"
  exit 1
fi

out="$work/qemu.log"
status=0
timeout 600 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial stdio \
  -semihosting-config enable=on,target=native -kernel "$work/build/tests/golden/headkit_golden_m4.elf" \
  | tr -d '\r' | tee "$out" || status=$?
# The image's exit status (semihosting) and its verdict line must agree.
if [[ "$corrupt" == "--corrupt" ]]; then
  [[ $status -ne 0 ]] && grep -q '^golden FAIL fixate' "$out" && ! grep -q '^GOLDEN PASS$' "$out"
else
  [[ $status -eq 0 ]] && grep -q '^GOLDEN PASS$' "$out"
fi
