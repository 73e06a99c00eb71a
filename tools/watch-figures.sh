#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# usage: tools/watch-figures.sh [HEADKIT_CLI] [--qemu]
# The visual loop's figures on the real firmware (headkit-sim, or the QEMU head with
# --qemu) through `headkit watch --json`, as markdown tables: pursuit at 10, 20 and
# 40 deg/s with 50 and 100 ms of visual delay, with the predictor and without; a 15 deg
# saccade's latency; the sway with the vestibular feed-forward and without. docs/vision.md
# keeps a run's output. About two minutes: each run is up to 3 s of real time on a fresh head
# (40 deg/s runs for 1.75 s: a longer sweep would pass the azimuths' soft limits).
set -euo pipefail
cli=${1:-build/release/tools/headkit/headkit}
device=${2:---sim}
run() { "$cli" "$device" --json watch "$@"; }
# field KEY.PATH [UNIT]: one value of the JSON on stdin; null (it did not happen) as "never".
field() { python3 -c 'import json,sys; v=json.load(sys.stdin)
for k in sys.argv[1].split("."): v=v[k]
unit=(" " + sys.argv[2]) if len(sys.argv) > 2 else ""
print("never" if v is None else (f"{v:.2f}{unit}" if isinstance(v,float) else f"{v}{unit}"))' "$@"; }

echo "| speed | delay | predictor RMS / worst | its vergence RMS | its axes meet / ball at | delay-free RMS / worst | delay-free lost frames |"
echo "|---|---|---|---|---|---|---|"
for delay in 50 100; do
  for speed in 10 20 40; do
    # A sweep of at most 70 deg: the azimuths' soft limits are +-40 deg.
    seconds=$(python3 -c "print(min(3.0, 70.0 / $speed))")
    p=$(run --speed "$speed" --delay-ms "$delay" --seconds "$seconds")
    n=$(run --speed "$speed" --delay-ms "$delay" --seconds "$seconds" --no-predictor)
    echo "| $speed deg/s | $delay ms | $(field retinal_px.rms <<<"$p") / $(field retinal_px.worst <<<"$p") px" \
      "| $(field vergence.rms_deg <<<"$p") deg" \
      "| $(field vergence.axes_meet_at_mm <<<"$p") / $(field vergence.ball_at_mm <<<"$p") mm" \
      "| $(field retinal_px.rms <<<"$n") / $(field retinal_px.worst <<<"$n") px" \
      "| $(field lost_frames <<<"$n") of $(field frames <<<"$n") |"
  done
done
echo
echo "| 15 deg jump | delay | saccade commanded | both eyes on the ball | saccades | RMS after |"
echo "|---|---|---|---|---|---|"
for delay in 50 100; do
  for mode in predictor delay-free; do
    flag=(); [[ $mode == delay-free ]] && flag=(--no-predictor)
    j=$(run --speed 0 --jump 15 --seconds 3 --delay-ms "$delay" "${flag[@]}")
    echo "| $mode | $delay ms | $(field saccade_latency_ms.commanded ms <<<"$j")" \
      "| $(field saccade_latency_ms.on_target ms <<<"$j") | $(field saccades <<<"$j")" \
      "| $(field retinal_px.second_half_rms <<<"$j") px |"
  done
done
echo
echo "| FLANGE sway, 40 deg/s peak | delay | RMS / worst | vergence RMS |"
echo "|---|---|---|---|"
for delay in 50 100; do
  for mode in vestibular vision-alone; do
    flag=(); [[ $mode == vision-alone ]] && flag=(--no-vestibular)
    j=$(run --speed 0 --sway 40 --seconds 3 --delay-ms "$delay" "${flag[@]}")
    echo "| $mode | $delay ms | $(field retinal_px.rms <<<"$j") / $(field retinal_px.worst <<<"$j") px" \
      "| $(field vergence.rms_deg deg <<<"$j") |"
  done
done
