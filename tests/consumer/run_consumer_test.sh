#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# usage: run_consumer_test.sh BUILD_DIR CONSUMER_SOURCE WORK_DIR CXX [CXXFLAGS [EXAMPLE_SOURCE [CLI [TRACKING_SOURCE]]]]
# CONSUMER_SOURCE/device.cpp is built through pkg-config and run against the installed
# headkit-sim; EXAMPLE_SOURCE (tools/examples/vision_program) is built with find_package
# and run against it too. CLI: ON (the default) when the build has the headkit CLI, whose
# install is then checked too; OFF for a build without it (HEADKIT_BUILD_CLI, the asan preset).
# TRACKING_SOURCE (tools/examples/tracking, given where headkit::vision is built) is built
# with find_package(headkit COMPONENTS vision) and run against the installed headkit-sim
# on its simulated cameras.
set -euo pipefail
build=$1 src=$2 work=$3 cxx=$4 flags=${5:-} example=${6:-} cli=${7:-ON} tracking=${8:-}
rm -rf "$work" && mkdir -p "$work"
prefix="$work/prefix"
sim=""
trap 'if [[ -n "$sim" ]]; then kill "$sim" 2>/dev/null || true; fi' EXIT
# start_sim NAME: the installed headkit-sim in the background; its pty in $port.
start_sim() {
  "$prefix/bin/headkit-sim" >"$work/sim-$1.out" 2>"$work/sim-$1.err" &
  sim=$!
  port=""
  for _ in $(seq 100); do
    port=$(sed -n 's/^port: //p' "$work/sim-$1.out" | head -1)
    [[ -n "$port" ]] && return 0
    sleep 0.1
  done
  echo "headkit-sim printed no port"; cat "$work/sim-$1.err"; exit 1
}
stop_sim() { kill "$sim" 2>/dev/null || true; wait "$sim" 2>/dev/null || true; sim=""; }
cmake --install "$build" --prefix "$prefix" >"$work/install.log"
if [[ $cli == ON ]]; then
  test -x "$prefix/bin/headkit" || { echo "the CLI was not installed"; exit 1; }
  "$prefix/bin/headkit" --version
fi

# 1. CMake: find_package(headkit) and headkit::host.
cmake -S "$src" -B "$work/cmake-build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" >"$work/configure.log"
cmake --build "$work/cmake-build" >"$work/build.log"
"$work/cmake-build/consumer"

# 2. pkg-config.
PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --exists headkit
# One version: pkg-config's is the installed CLI's and the installed header's.
pc_version=$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --modversion headkit)
grep -q "HEADKIT_VERSION_STRING \"$pc_version\"" "$prefix/include/headkit/shared/version.hpp" ||
  { echo "pkg-config says $pc_version, the installed version.hpp does not"; exit 1; }
if [[ -x "$prefix/bin/headkit" ]]; then
  [[ "$("$prefix/bin/headkit" --version)" == "headkit $pc_version" ]] ||
    { echo "pkg-config says $pc_version, headkit --version says otherwise"; exit 1; }
fi
# shellcheck disable=SC2046
# shellcheck disable=SC2086
"$cxx" -std=c++17 $flags "$src/main.cpp" -o "$work/consumer-pc" $(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs headkit)
"$work/consumer-pc"

# 3. A device program through pkg-config, as most users type it (no --static): it opens a
# HeadClient, so libserialport must come with `--libs` for the static libheadkit.
# shellcheck disable=SC2046
# shellcheck disable=SC2086
"$cxx" -std=c++17 $flags "$src/device.cpp" -o "$work/device-pc" $(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs headkit)
start_sim device
"$work/device-pc" "$port"
stop_sim

# run_example NAME SOURCE [ARGS...]: an example built out of tree with find_package(headkit)
# and run against a fresh installed simulator (its pty first, then ARGS).
run_example() {
  local name=$1 source=$2
  shift 2
  cmake -S "$source" -B "$work/$name-build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_COMPILER="$cxx" \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" >"$work/$name-configure.log"
  cmake --build "$work/$name-build" >"$work/$name-build.log"
  start_sim "$name"
  "$work/$name-build/$name" "$port" "$@"
  stop_sim
}

# 4. The example vision program; 5. the tracking example (headkit::vision).
if [[ -n "$example" ]]; then run_example vision_program "$example"; fi
if [[ -n "$tracking" ]]; then run_example tracking "$tracking"; fi
echo "consumer test passed"
