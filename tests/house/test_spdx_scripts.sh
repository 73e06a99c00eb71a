#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# usage: test_spdx_scripts.sh SOURCE_DIR
# tools/add-spdx.sh and tools/check-spdx.sh on a small made-up repository: the check fails
# naming exactly the files without the line; add puts it first (second after a shebang) in
# each file's comment syntax, keeps a script executable and leaves binary and other files
# alone; the check then passes, and a second add changes nothing.
set -euo pipefail
source "$(dirname "$0")/scratch_repo.sh"
scratch_repo "$1" spdx-files.sh add-spdx.sh check-spdx.sh
mkdir -p src/sub corpus
printf 'int f();\n' >src/a.cpp
printf '#pragma once\n' >src/sub/b.hpp
printf '#define V "@V@"\n' >src/v.hpp.in
printf 'add_library(x a.cpp)\n' >src/CMakeLists.txt
printf 'set(X 1)\n' >src/x.cmake
printf 'MEMORY {}\n' >src/link.ld
printf '#!/usr/bin/env bash\necho hi\n' >src/run.sh && chmod +x src/run.sh
printf '#!/usr/bin/env bash\necho ci\n' >src/ci && chmod +x src/ci
printf '// SPDX-License-Identifier: MIT\nint g();\n' >src/has.cpp
printf 'notes\n' >src/notes.md
printf '\x00\x01#!\x00' >corpus/frame
git add -A
git -c user.name=t -c user.email=t@t commit -qm start

expected="src/CMakeLists.txt src/a.cpp src/ci src/link.ld src/run.sh src/sub/b.hpp src/v.hpp.in src/x.cmake"
if out=$(bash tools/check-spdx.sh); then fail "check-spdx passed on files without the line"; fi
named=$(echo "$out" | sed -n 's/^no SPDX-License-Identifier line: //p' | grep -v '^tools/' | sort | tr '\n' ' ')
[[ "$named" == "$expected " ]] || fail "check-spdx named '$named', expected '$expected '"

bash tools/add-spdx.sh | grep -q 'added to 8 files' || fail "add-spdx did not add the line to 8 files"
[[ "$(head -n 1 src/a.cpp)" == "// SPDX-License-Identifier: MIT" && "$(sed -n 2p src/a.cpp)" == "int f();" ]] ||
  fail "a.cpp: $(cat src/a.cpp)"
[[ "$(head -n 1 src/v.hpp.in)" == "// SPDX-License-Identifier: MIT" ]] || fail "v.hpp.in: $(cat src/v.hpp.in)"
[[ "$(head -n 1 src/CMakeLists.txt)" == "# SPDX-License-Identifier: MIT" ]] || fail "CMakeLists.txt"
[[ "$(head -n 1 src/link.ld)" == "/* SPDX-License-Identifier: MIT */" ]] || fail "link.ld: $(cat src/link.ld)"
for s in src/run.sh src/ci; do
  [[ "$(head -n 1 $s)" == "#!/usr/bin/env bash" && "$(sed -n 2p $s)" == "# SPDX-License-Identifier: MIT" ]] ||
    fail "$s: the line must follow the shebang: $(cat $s)"
  [[ -x $s ]] || fail "$s lost its executable bit"
done
[[ "$(grep -c SPDX src/has.cpp)" == 1 ]] || fail "has.cpp got a second line"
git diff --quiet -- src/notes.md corpus/frame src/has.cpp || fail "add-spdx changed a file it should leave alone"

bash tools/check-spdx.sh >/dev/null || fail "check-spdx failed after add-spdx"
git add -A
bash tools/add-spdx.sh | grep -q 'added to 0 files' || fail "a second add-spdx added lines"
git diff --quiet || fail "a second add-spdx changed files"
echo "spdx scripts: ok"
