#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# usage: check_traces.sh MAKE_TRACE FRAMEDUMP TRACES_DIR WORK_DIR
# The codec must still produce the committed golden byte traces, and the dump tool must
# still decode them to the committed text. Regenerate deliberately (and review the diff):
#   MAKE_TRACE traces/host_to_device.bin traces/device_to_host.bin
#   FRAMEDUMP traces/host_to_device.bin > traces/host_to_device.txt  (and the other)
set -euo pipefail
make_trace=$1 framedump=$2 traces=$3 work=$4
mkdir -p "$work"
"$make_trace" "$work/host_to_device.bin" "$work/device_to_host.bin"
for side in host_to_device device_to_host; do
  cmp "$traces/$side.bin" "$work/$side.bin" || { echo "the wire format of $side changed"; exit 1; }
  "$framedump" "$traces/$side.bin" > "$work/$side.txt"
  diff -u "$traces/$side.txt" "$work/$side.txt" || { echo "the dump of $side changed"; exit 1; }
done
echo "golden traces unchanged"
