#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# usage: tools/check-spdx.sh
# Fails, naming each, when a tracked source, script or CMake file lacks its
# `SPDX-License-Identifier: MIT` line (LICENSE). tools/add-spdx.sh adds the missing ones.
set -euo pipefail
cd "$(dirname "$0")/.."
source tools/spdx-files.sh
missing=()
while IFS= read -r -d '' f; do
  spdx_present "$f" || missing+=("$f")
done < <(spdx_files)
if ((${#missing[@]} > 0)); then
  printf 'no SPDX-License-Identifier line: %s\n' "${missing[@]}"
  echo "check-spdx: ${#missing[@]} files lack the licence line (add it: bash tools/add-spdx.sh)"
  exit 1
fi
echo "check-spdx: every source, script and CMake file names its licence"
