# SPDX-License-Identifier: MIT
"""The dependency rule between the project's layers, checked on every #include.

usage: python3 tools/check_layers.py [SOURCE_DIR]     check the tree (default: this checkout)
       python3 tools/check_layers.py --self-test      prove the check finds each kind of breach

The rule (README.md "Layout", docs/architecture.md):
  shared, protocol   depend on nothing (not even each other)
  firmware           on shared and protocol
  boards             on firmware, shared, protocol (and each other: sim and the images use plant)
  host               on shared and protocol (and Eigen, pybind11, the OS)
  tools              on host, and of protocol only headkit/protocol/units.hpp
and shared, protocol and firmware, which run on a Cortex-M with no OS, include no host code,
no Eigen and no OS header: of the system headers only the freestanding ones below.

An include is placed in a layer by its path: headkit/shared/, headkit/protocol/,
headkit/firmware/, headkit/plant/ and headkit/sim/ (boards), any other headkit/... (host).
A quoted include without headkit/ must be a file of the including layer's own folder.
tests/ may include anything. Prints one line per breach (file:line: what, and the rule) and
exits 1 if there is any.
"""
import os
import re
import sys
import tempfile

LAYERS = ("shared", "protocol", "firmware", "boards", "host", "tools")

# Which layers each layer may include.
ALLOWED = {
    "shared": {"shared"},
    "protocol": {"protocol"},
    "firmware": {"firmware", "shared", "protocol"},
    "boards": {"boards", "firmware", "shared", "protocol"},
    "host": {"host", "shared", "protocol"},
    "tools": {"tools", "host"},
}
# Single headers a layer may include beyond ALLOWED: the CLI reads and writes the wire's units.
ALLOWED_HEADERS = {
    "tools": {"headkit/protocol/units.hpp"},
}
# The layers that build for a Cortex-M without an OS, and the system headers they may use:
# the freestanding C and C++ headers, and <math.h> (newlib's libm on the Cortex-M builds).
FREESTANDING_LAYERS = {"shared", "protocol", "firmware"}
FREESTANDING_HEADERS = {
    "stddef.h", "stdint.h", "stdbool.h", "stdarg.h", "stdalign.h", "float.h", "limits.h", "iso646.h",
    "cstddef", "cstdint", "cstdarg", "cfloat", "climits",
    "type_traits", "limits", "new", "initializer_list", "utility", "atomic",
    "math.h", "cmath",
}
SOURCE_SUFFIXES = (".cpp", ".hpp", ".h", ".c", ".cc", ".hpp.in", ".h.in")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def layer_of_header(path):
    """The layer a headkit/... include belongs to, or None for anything else."""
    parts = path.split("/")
    if parts[0] != "headkit" or len(parts) < 2:
        return None
    return {"shared": "shared", "protocol": "protocol", "firmware": "firmware",
            "plant": "boards", "sim": "boards"}.get(parts[1], "host")


def local_header_exists(root, layer, including_file, name):
    """A quoted include without headkit/: beside the file, or anywhere in the layer's folder."""
    if os.path.exists(os.path.join(os.path.dirname(including_file), name)):
        return True
    base = os.path.basename(name)
    for dirpath, _, files in os.walk(os.path.join(root, layer)):
        if base in files and os.path.join(dirpath, base).endswith(name):
            return True
    return False


def check_file(root, layer, path):
    rel = os.path.relpath(path, root)
    breaches = []
    with open(path, encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            quote, name = m.groups()
            where = f"{rel}:{number}: {layer} includes {quote}{name}{'>' if quote == '<' else quote}"
            target = layer_of_header(name)
            if target is not None:
                if target not in ALLOWED[layer] and name not in ALLOWED_HEADERS.get(layer, ()):
                    may = ", ".join(sorted(ALLOWED[layer] - {layer}) + sorted(ALLOWED_HEADERS.get(layer, ())))
                    breaches.append(f"{where}, a {target} header ({layer} may include {may or 'nothing of the project'})")
            elif quote == '"':
                if not local_header_exists(root, layer, path, name):
                    breaches.append(f"{where}, which is not a file of {layer}/")
            elif layer in FREESTANDING_LAYERS and name not in FREESTANDING_HEADERS:
                breaches.append(f"{where}, not a freestanding header ({layer} runs with no OS, "
                                "no Eigen, no host code)")
    return breaches


def check_tree(root):
    breaches = []
    for layer in LAYERS:
        top = os.path.join(root, layer)
        for dirpath, dirnames, files in os.walk(top):
            dirnames[:] = sorted(d for d in dirnames if d != "build" and not d.startswith("."))
            for name in sorted(files):
                if name.endswith(SOURCE_SUFFIXES):
                    breaches += check_file(root, layer, os.path.join(dirpath, name))
    return breaches


def self_test():
    """Each kind of breach in a small made-up tree must be found, and a clean tree pass."""
    cases = {
        "shared/a.hpp": ('#include "headkit/protocol/frame.hpp"', "a protocol header"),
        "protocol/b.hpp": ('#include "headkit/shared/fixed.hpp"', "a shared header"),
        "firmware/c.cpp": ('#include "headkit/device/session.hpp"', "a host header"),
        "firmware/d.cpp": ("#include <Eigen/Core>", "not a freestanding header"),
        "shared/e.cpp": ("#include <unistd.h>", "not a freestanding header"),
        "boards/f.cpp": ('#include "headkit/error.hpp"', "a host header"),
        "host/g.cpp": ('#include "headkit/firmware/board.hpp"', "a firmware header"),
        "host/h.cpp": ('#include "headkit/plant/gearmotor_plant.hpp"', "a boards header"),
        "tools/i.cpp": ('#include "headkit/protocol/frame.hpp"', "a protocol header"),
        "tools/j.cpp": ('#include "missing.hpp"', "not a file of tools/"),
    }
    clean = {
        "shared/ok.hpp": "#include <stdint.h>\n#include \"headkit/shared/fixed.hpp\"\n",
        "firmware/ok.cpp": "#include <math.h>\n#include \"headkit/protocol/frame.hpp\"\n#include \"local.hpp\"\n",
        "firmware/local.hpp": "#include <stddef.h>\n",
        "boards/ok.cpp": "#include <unistd.h>\n#include \"headkit/firmware/board.hpp\"\n#include \"headkit/plant/p.hpp\"\n",
        "host/ok.cpp": "#include <Eigen/Core>\n#include \"headkit/shared/eye.hpp\"\n#include \"headkit/device/s.hpp\"\n",
        "tools/ok.cpp": "#include <CLI/CLI.hpp>\n#include \"headkit/headkit.hpp\"\n#include \"headkit/protocol/units.hpp\"\n",
    }
    failures = []
    with tempfile.TemporaryDirectory() as root:
        def write(rel, text):
            os.makedirs(os.path.join(root, os.path.dirname(rel)), exist_ok=True)
            with open(os.path.join(root, rel), "w") as f:
                f.write(text)
        for rel, text in clean.items():
            write(rel, text)
        if check_tree(root):
            failures.append(f"a clean tree was reported: {check_tree(root)}")
        for rel, (line, expected) in cases.items():
            write(rel, line + "\n")
            found = check_tree(root)
            if len(found) != 1 or not found[0].startswith(rel + ":1:") or expected not in found[0]:
                failures.append(f"{rel} ({line}): expected one breach saying '{expected}', got {found}")
            os.remove(os.path.join(root, rel))
    for f in failures:
        print("self-test:", f)
    print(f"self-test: {len(cases) - len(failures)} of {len(cases)} breaches found" if not failures
          else "self-test FAILED")
    return 1 if failures else 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) > 2:
        print(__doc__.splitlines()[2], file=sys.stderr)
        return 2
    root = os.path.abspath(argv[1] if len(argv) == 2 else os.path.join(os.path.dirname(__file__), ".."))
    if not all(os.path.isdir(os.path.join(root, layer)) for layer in LAYERS):
        print(f"check_layers: {root} is not a headkit checkout (no {'/, '.join(LAYERS)}/)", file=sys.stderr)
        return 2
    breaches = check_tree(root)
    for b in breaches:
        print(b)
    print(f"layers: {len(breaches)} includes cross the dependency rule" if breaches
          else "layers: every include keeps the dependency rule")
    return 1 if breaches else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
