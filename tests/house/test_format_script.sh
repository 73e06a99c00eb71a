#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# usage: test_format_script.sh SOURCE_DIR
# tools/check-format.sh on a made-up repository with the project's .clang-format: it fails
# naming the one file laid out otherwise (and leaves it as it was), --fix rewrites that
# file only, and the check then passes.
set -euo pipefail
source "$(dirname "$0")/scratch_repo.sh"
scratch_repo "$1" check-format.sh
cp "$src/.clang-format" .
mkdir -p src
printf 'int good(int x) { return x + 1; }\n' >src/good.cpp
printf 'int   bad( int x ){\nreturn x+1;}\n' >src/bad.cpp
printf 'int   not_cpp( int x ){}\n' >src/notes.txt
git add -A
cp src/bad.cpp bad.orig

if out=$(bash tools/check-format.sh); then fail "check-format passed a file laid out otherwise"; fi
[[ "$(echo "$out" | grep -c '^needs formatting:')" == 1 ]] && echo "$out" | grep -q '^needs formatting: src/bad.cpp' ||
  fail "check-format should name src/bad.cpp alone: $out"
cmp -s src/bad.cpp bad.orig || fail "check-format changed the file it checked"

bash tools/check-format.sh --fix >/dev/null
[[ "$(cat src/bad.cpp)" == "int bad(int x) { return x + 1; }" ]] || fail "--fix gave: $(cat src/bad.cpp)"
git diff --quiet -- src/good.cpp src/notes.txt || fail "--fix changed a file it should leave alone"
bash tools/check-format.sh >/dev/null || fail "check-format failed after --fix"
echo "format script: ok"
