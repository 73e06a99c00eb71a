# SPDX-License-Identifier: MIT
"""What the suites share: the build tree (ctest passes it in HEADKIT_BUILD_DIR) and an
install of it into a scratch prefix, made once a session, for the tests of the installed
package (test_installed.py) and of the README's blocks (test_readme.py)."""
import os
import pathlib
import subprocess
import sys

import pytest


def required_env(name):
    value = os.environ.get(name, "")
    if not value:
        pytest.fail("%s is not set (ctest sets it; see tests/python/CMakeLists.txt)" % name)
    return value


@pytest.fixture(scope="session")
def build_dir():
    return pathlib.Path(required_env("HEADKIT_BUILD_DIR"))


@pytest.fixture(scope="session")
def installed_prefix(build_dir, tmp_path_factory):
    prefix = tmp_path_factory.mktemp("prefix")
    subprocess.run(["cmake", "--install", str(build_dir), "--prefix", str(prefix)], check=True,
                   stdout=subprocess.DEVNULL)
    return prefix


def installed_python_path(prefix):
    """Where the install put the package: PREFIX/lib/python3.X/dist-packages."""
    return prefix / "lib" / ("python%d.%d" % sys.version_info[:2]) / "dist-packages"


def clean_env(**extra):
    """The environment of a user who set nothing: no HEADKIT_SIM, no build tree on PATH."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("HEADKIT_") and k != "PYTHONPATH"}
    env["PATH"] = "/usr/bin:/bin"
    env.update(extra)
    return env
