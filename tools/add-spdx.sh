#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# usage: tools/add-spdx.sh
# Adds the licence line (`// SPDX-License-Identifier: MIT`, or `#` / `/* */` as the file's
# syntax has it) to every tracked source, script and CMake file that lacks one: as the
# first line, or the second after a shebang. Idempotent: a file that has it is untouched.
# tools/check-spdx.sh checks the same files.
set -euo pipefail
cd "$(dirname "$0")/.."
source tools/spdx-files.sh
added=0
while IFS= read -r -d '' f; do
  spdx_present "$f" && continue
  line=$(spdx_line "$f")
  tmp=$(mktemp)
  if spdx_shebang "$f"; then
    { head -n 1 "$f"; echo "$line"; tail -n +2 "$f"; } >"$tmp"
  else
    { echo "$line"; cat "$f"; } >"$tmp"
  fi
  # Into the file itself (not a rename), so its mode (a script's x bit) stays as it was.
  cat "$tmp" >"$f"
  rm -f "$tmp"
  added=$((added + 1))
done < <(spdx_files)
echo "add-spdx: the licence line added to $added files"
