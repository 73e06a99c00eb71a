# SPDX-License-Identifier: MIT
# Installs the package into a scratch prefix and builds a tiny out-of-tree vision program
# against it twice: with find_package(headkit) and with pkg-config; then builds
# tools/examples/vision_program the same way and runs it against the installed
# headkit-sim, and tools/examples/tracking too where headkit::vision is built. The consumers get the build's own compiler flags, so a sanitizer build
# links its sanitized library.
add_test(NAME package.out_of_tree_consumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer_test.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/project ${CMAKE_CURRENT_BINARY_DIR}/work ${CMAKE_CXX_COMPILER}
                 "${CMAKE_CXX_FLAGS}" ${PROJECT_SOURCE_DIR}/tools/examples/vision_program
                 $<IF:$<BOOL:${HEADKIT_BUILD_CLI}>,ON,OFF>
                 $<$<TARGET_EXISTS:headkit_vision>:${PROJECT_SOURCE_DIR}/tools/examples/tracking>)
set_tests_properties(package.out_of_tree_consumer PROPERTIES RESOURCE_LOCK build_tree TIMEOUT 300 RUN_SERIAL TRUE)
