# SPDX-License-Identifier: MIT
# The Python bindings under pytest: the build tree's package, the radians table against the
# CLI, an install of this build into a scratch prefix (test_installed.py, test_readme.py),
# and every code block of README.md. No HEADKIT_SIM: the package finds headkit-sim itself.
add_test(NAME python.bindings
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
# Serial for the same reason as the device tests: it holds headkit-sim to gaze figures. The
# install reads the whole build tree, as the package consumer test's does.
set_tests_properties(python.bindings PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE RESOURCE_LOCK build_tree
  ENVIRONMENT "PYTHONPATH=${HEADKIT_PYTHON_DIR};HEADKIT_CLI=$<TARGET_FILE:headkit_cli>;HEADKIT_BUILD_DIR=${CMAKE_BINARY_DIR}")
