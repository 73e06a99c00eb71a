# The Python bindings under pytest: against the build tree's package and headkit-sim.
add_test(NAME python.bindings
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
# Serial for the same reason as the device tests: it holds headkit-sim to gaze figures.
set_tests_properties(python.bindings PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE
  ENVIRONMENT "PYTHONPATH=${HEADKIT_PYTHON_DIR};HEADKIT_SIM=$<TARGET_FILE:headkit-sim>")
