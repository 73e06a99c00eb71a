# SPDX-License-Identifier: MIT
# Sourced by the tests of the house scripts: `fail MESSAGE` ends the test, and
# `scratch_repo SOURCE_DIR SCRIPT...` makes an empty git repository in a temporary folder
# (removed on exit), copies the named tools/ scripts of SOURCE_DIR into it and enters it;
# $src is then SOURCE_DIR as an absolute path.
fail() {
  echo "FAIL: $*"
  exit 1
}

scratch_repo() {
  local script
  src=$(cd "$1" && pwd)
  shift
  scratch=$(mktemp -d)
  trap 'rm -rf "$scratch"' EXIT
  cd "$scratch"
  git init -q .
  mkdir -p tools
  for script in "$@"; do cp "$src/tools/$script" tools/; done
}
