#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# usage: tools/check-format.sh [--fix]
# Checks every tracked C/C++ file (.cpp, .hpp, .h, .c, .cc) against .clang-format without
# changing it: names each file clang-format would change, with how many of its lines, and
# exits 1 if there is any. --fix rewrites them in place instead.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || { echo "check-format: clang-format is not installed (tools/install-deps.sh)" >&2; exit 2; }
fix=0
case "${1:-}" in
  "") ;;
  --fix) fix=1 ;;
  *) echo "usage: tools/check-format.sh [--fix]" >&2; exit 2 ;;
esac

mapfile -d '' files < <(git ls-files -z -- '*.cpp' '*.hpp' '*.h' '*.c' '*.cc')
if ((fix)); then
  printf '%s\0' "${files[@]}" | xargs -0 -n 16 clang-format -i --style=file
  echo "check-format: ${#files[@]} files formatted"
  exit 0
fi

unformatted=0 lines=0
for f in "${files[@]}"; do
  # Lines of the file that clang-format would replace.
  n=$(clang-format --style=file "$f" | diff "$f" - | grep -c '^<' || true)
  if ((n > 0)); then
    echo "needs formatting: $f ($n lines)"
    unformatted=$((unformatted + 1)) lines=$((lines + n))
  fi
done
if ((unformatted > 0)); then
  echo "check-format: $unformatted of ${#files[@]} files, $lines lines, differ from .clang-format (bash tools/check-format.sh --fix)"
  exit 1
fi
echo "check-format: all ${#files[@]} C/C++ files match .clang-format"
