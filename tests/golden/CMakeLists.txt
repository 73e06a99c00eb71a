# SPDX-License-Identifier: MIT
if(CMAKE_CROSSCOMPILING)
  # The ARM half: built with the header the host half wrote (HEADKIT_GOLDEN_EXPECTED).
  if(HEADKIT_GOLDEN_EXPECTED)
    get_filename_component(_golden_dir ${HEADKIT_GOLDEN_EXPECTED} DIRECTORY)
    add_executable(headkit_golden_m4 golden_m4.cpp)
    target_include_directories(headkit_golden_m4 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${_golden_dir})
    target_link_libraries(headkit_golden_m4 PRIVATE headkit_shared)
    headkit_strict(headkit_golden_m4)
    headkit_qemu_an386_executable(headkit_golden_m4)
  endif()
else()
  add_executable(headkit_golden_gen golden_gen.cpp)
  target_link_libraries(headkit_golden_gen PRIVATE headkit_shared)
  headkit_strict(headkit_golden_gen)
  # Host build -> header -> Cortex-M4 build -> run under qemu-system-arm: bit-identical?
  add_test(NAME golden.cortex_m4_bit_identical
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_golden_qemu.sh $<TARGET_FILE:headkit_golden_gen>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/arm)
  add_test(NAME golden.detects_a_difference
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_golden_qemu.sh $<TARGET_FILE:headkit_golden_gen>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/arm-corrupt --corrupt)
  set_tests_properties(golden.cortex_m4_bit_identical golden.detects_a_difference PROPERTIES TIMEOUT 900)

  # Golden byte traces of a session, decoded by headkit-framedump.
  add_executable(headkit_make_trace make_trace.cpp)
  target_link_libraries(headkit_make_trace PRIVATE headkit_protocol)
  headkit_strict(headkit_make_trace)
  add_test(NAME golden.session_byte_traces
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_traces.sh $<TARGET_FILE:headkit_make_trace>
                   $<TARGET_FILE:headkit_framedump> ${CMAKE_CURRENT_SOURCE_DIR}/traces ${CMAKE_CURRENT_BINARY_DIR}/traces)
endif()
