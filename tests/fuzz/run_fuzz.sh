#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# usage: tests/fuzz/run_fuzz.sh [SECONDS]
# Builds the protocol fuzz target with the fuzz preset (clang, libFuzzer + ASan + UBSan, in
# build/fuzz) and runs it for a bounded time (default 60 s) over a copy of the committed
# corpus. Fails on any crash or sanitizer report.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-60}
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j"$(nproc)" >/dev/null
work=build/fuzz/run
rm -rf "$work/corpus"
mkdir -p "$work/corpus"
cp tests/fuzz/corpus/* "$work/corpus/"
build/fuzz/tests/fuzz/headkit_fuzz_protocol -max_total_time="$seconds" -max_len=2048 -print_final_stats=1 \
  "$work/corpus" 2>&1 | tail -15
