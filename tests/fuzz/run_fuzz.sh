#!/usr/bin/env bash
# usage: run_fuzz.sh SOURCE_DIR WORK_DIR SECONDS
# Builds the protocol fuzz target with clang (libFuzzer + ASan + UBSan) and runs it for a
# bounded time over a copy of the committed corpus. Fails on any crash or sanitizer report.
set -euo pipefail
src=$1 work=$2 seconds=${3:-60}
mkdir -p "$work/corpus"
cp "$src"/tests/fuzz/corpus/* "$work/corpus/"
clang++ -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
  -I "$src/protocol/include" "$src/tests/fuzz/fuzz_protocol.cpp" "$src"/protocol/src/{cobs,frame,schema_check}.cpp \
  -o "$work/fuzz_protocol"
"$work/fuzz_protocol" -max_total_time="$seconds" -max_len=2048 -print_final_stats=1 "$work/corpus" 2>&1 |
  tail -15
