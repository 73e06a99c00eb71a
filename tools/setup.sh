#!/usr/bin/env bash
# Set-up and main job in one: install what is missing from Debian, build (Release), and
# run the main job. With no head attached that is, for now, the kinematics demo: from the
# INIT location fixate points, project them into both eyes, triangulate them back.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)" >/dev/null
exec build/release/tools/headkit/headkit demo "$@"
