# SPDX-License-Identifier: MIT
"""Every code block of README.md, as written.

Blocks are fenced with a language: `python` blocks run under this interpreter with the
build tree's package and no HEADKIT_SIM; the `cmake` block and the `cpp` program are built
together against an install of this build (the `cpp` block as my_vision_program.cpp, the
name the cmake block gives) and run; `sh` blocks run with bash in a scratch directory that
holds those files, with the install's bin/ and pkg-config directory found. A block that is
not safe or not meant to run here (it installs packages, runs for minutes, needs a probe,
shows a synopsis with placeholders) says `illustrative` after its language; those are only
checked to parse (bash -n) and to name scripts that exist. `text` blocks are not code.
"""
import pathlib
import re
import subprocess
import sys

import pytest

from conftest import clean_env

ROOT = pathlib.Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
FENCE = re.compile(r"^```(\S*)[ \t]*([^\n]*)\n(.*?)^```[ \t]*$", re.S | re.M)
LANGUAGES = {"python", "cpp", "cmake", "sh", "text"}


def blocks(language=None, runnable=None):
    """(language, illustrative, code, line) of the README's fenced blocks."""
    text = README.read_text()
    found = []
    for m in FENCE.finditer(text):
        line = text.count("\n", 0, m.start()) + 1
        found.append((m.group(1), m.group(2).strip() == "illustrative", m.group(3), line))
    return [b for b in found if (language is None or b[0] == language) and (runnable is None or b[1] != runnable)]


def ids(found):
    return ["README.md:%d" % b[3] for b in found]


def test_every_block_names_its_language_and_the_illustrative_list_is_short():
    found = blocks()
    assert len(found) >= 10
    assert {b[0] for b in found} <= LANGUAGES, [b[3] for b in found if b[0] not in LANGUAGES]
    # Only shell can be illustrative: the code in the other languages always runs.
    assert all(b[0] == "sh" for b in found if b[1])
    assert len([b for b in found if b[1]]) <= 6


@pytest.mark.parametrize("block", blocks("python"), ids=ids(blocks("python")))
def test_a_python_block_runs_as_written(block, build_dir, tmp_path):
    out = subprocess.run([sys.executable, "-c", block[2]], cwd=tmp_path, capture_output=True, text=True, timeout=120,
                         env=clean_env(PYTHONPATH=str(build_dir / "host" / "python")))
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip(), "the block printed nothing"


def test_the_first_python_example_triangulates_back(build_dir, tmp_path):
    first = blocks("python")[0][2]
    assert len(first.strip().splitlines()) == 5
    out = subprocess.run([sys.executable, "-c", first], cwd=tmp_path, capture_output=True, text=True,
                         env=clean_env(PYTHONPATH=str(build_dir / "host" / "python")), check=True)
    assert float(out.stdout) < 1e-6


@pytest.fixture(scope="module")
def program_dir(tmp_path_factory):
    """A scratch directory with the README's cpp program and its cmake lines as a project."""
    (cpp,) = blocks("cpp")
    (cmake,) = blocks("cmake")
    work = tmp_path_factory.mktemp("readme")
    (work / "my_vision_program.cpp").write_text(cpp[2])
    (work / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.22)\nproject(readme LANGUAGES CXX)\n"
        "add_executable(my_vision_program my_vision_program.cpp)\n" + cmake[2])
    return work


def test_the_cmake_and_cpp_blocks_build_against_the_install_and_run(program_dir, installed_prefix):
    build = program_dir / "build"
    env = clean_env()
    subprocess.run(["cmake", "-S", str(program_dir), "-B", str(build), "-DCMAKE_PREFIX_PATH=%s" % installed_prefix],
                   check=True, env=env, capture_output=True)
    subprocess.run(["cmake", "--build", str(build)], check=True, env=env, capture_output=True)
    out = subprocess.run([str(build / "my_vision_program")], capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stdout + out.stderr
    assert out.stdout.strip()


@pytest.mark.parametrize("block", blocks("sh", runnable=True), ids=ids(blocks("sh", runnable=True)))
def test_a_shell_block_runs_as_written(block, program_dir, installed_prefix):
    env = clean_env(PATH="%s:/usr/bin:/bin" % (installed_prefix / "bin"),
                    PKG_CONFIG_PATH=str(installed_prefix / "lib" / "pkgconfig"))
    out = subprocess.run(["bash", "-euo", "pipefail", "-c", block[2]], cwd=program_dir, capture_output=True,
                         text=True, env=env, timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr


@pytest.mark.parametrize("block", blocks("sh", runnable=False), ids=ids(blocks("sh", runnable=False)))
def test_an_illustrative_block_parses_and_names_scripts_that_exist(block):
    check = subprocess.run(["bash", "-n"], input=block[2], capture_output=True, text=True)
    assert check.returncode == 0, check.stderr
    for script in re.findall(r"(?:^|\s)((?:tools|boards)/[\w./-]+\.sh)\b", block[2]):
        assert (ROOT / script).is_file(), script
