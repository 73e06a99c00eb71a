#!/usr/bin/env bash
# usage: run_consumer_test.sh BUILD_DIR CONSUMER_SOURCE WORK_DIR CXX [CXXFLAGS [EXAMPLE_SOURCE]]
# EXAMPLE_SOURCE (tools/examples/vision_program) is built the same way and run against the
# installed headkit-sim.
set -euo pipefail
build=$1 src=$2 work=$3 cxx=$4 flags=${5:-} example=${6:-}
rm -rf "$work" && mkdir -p "$work"
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" >"$work/install.log"
test -x "$prefix/bin/headkit" || { echo "the CLI was not installed"; exit 1; }
"$prefix/bin/headkit" --version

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
"$cxx" -std=c++17 $flags "$src/main.cpp" -o "$work/consumer-pc" $(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --static --cflags --libs headkit)
"$work/consumer-pc"

# 3. The example vision program, against the installed simulator.
if [[ -n "$example" ]]; then
  cmake -S "$example" -B "$work/example-build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_COMPILER="$cxx" \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" >"$work/example-configure.log"
  cmake --build "$work/example-build" >"$work/example-build.log"
  "$prefix/bin/headkit-sim" >"$work/sim.out" 2>"$work/sim.err" &
  sim=$!
  trap 'kill "$sim" 2>/dev/null || true' EXIT
  port=""
  for _ in $(seq 100); do
    port=$(sed -n 's/^port: //p' "$work/sim.out" | head -1)
    [[ -n "$port" ]] && break
    sleep 0.1
  done
  [[ -n "$port" ]] || { echo "headkit-sim printed no port"; cat "$work/sim.err"; exit 1; }
  "$work/example-build/vision_program" "$port"
fi
echo "consumer test passed"
