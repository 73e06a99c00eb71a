# SPDX-License-Identifier: MIT
# Sourced by tools/add-spdx.sh and tools/check-spdx.sh: which files carry the licence line
# and how each kind writes it. Run from the checkout's root.

# Every tracked source, script and CMake file (NUL-separated): C/C++ and their .in
# templates, shell and Python, CMake, linker scripts, pkg-config templates, and any other
# tracked file that starts with a shebang (.ci/run).
spdx_files() {
  git ls-files -z | while IFS= read -r -d '' f; do
    [[ -f "$f" ]] || continue
    case "$f" in
      *.cpp | *.hpp | *.h | *.c | *.cc | *.hpp.in | *.h.in | *.sh | *.py | *.cmake | *.cmake.in | \
        */CMakeLists.txt | CMakeLists.txt | *.ld | *.pc.in) printf '%s\0' "$f" ;;
      *) spdx_shebang "$f" && printf '%s\0' "$f" ;;
    esac
  done
}

# Whether FILE starts with #! (binary files, the fuzz corpus, read safely).
spdx_shebang() {
  [[ "$(head -c 2 "$1" | tr -d '\0')" == "#!" ]]
}

# The licence line in FILE's own comment syntax.
spdx_line() {
  case "$1" in
    *.cpp | *.hpp | *.h | *.c | *.cc | *.hpp.in | *.h.in) echo "// SPDX-License-Identifier: MIT" ;;
    *.ld) echo "/* SPDX-License-Identifier: MIT */" ;;
    *) echo "# SPDX-License-Identifier: MIT" ;;
  esac
}

# Whether FILE already names its licence: in its first three lines (after a shebang and
# an encoding or mode line, if any).
spdx_present() {
  head -n 3 "$1" | grep -q 'SPDX-License-Identifier:'
}
