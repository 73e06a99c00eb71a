# SPDX-License-Identifier: MIT
# Frame safety is a compile-time property, so it is tested by compiling. Case 0 is built
# with everything (the control: the file is otherwise fine); the wrong cases are built by
# ctest, which passes only when the compiler rejects them for the frame mismatch.
set(_frame_includes $<TARGET_PROPERTY:headkit_host,INTERFACE_INCLUDE_DIRECTORIES>)
foreach(case 0 1 2 3 4)
  add_library(compile_fail_case${case} OBJECT wrong_frames.cpp)
  target_compile_definitions(compile_fail_case${case} PRIVATE HEADKIT_CASE=${case})
  # Headers only: no build dependency on the library, so ctest can build these alone.
  target_include_directories(compile_fail_case${case} PRIVATE ${_frame_includes})
  target_link_libraries(compile_fail_case${case} PRIVATE Eigen3::Eigen headkit_shared)
  if(NOT case EQUAL 0)
    set_target_properties(compile_fail_case${case} PROPERTIES EXCLUDE_FROM_ALL ON)
    add_test(NAME frames.wrong_composition_rejected.case${case}
             COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target compile_fail_case${case})
    # Must fail, and for the frame mismatch (no operator*/conversion), not for anything else.
    set_tests_properties(frames.wrong_composition_rejected.case${case} PROPERTIES
      PASS_REGULAR_EXPRESSION "no match for [^ ]*operator[*+]|conversion from [^ ]*Point<headkit::frame::Lab>[^ ]* to non-scalar type [^ ]*Point<headkit::frame::Flange>"
      RESOURCE_LOCK build_tree)
  endif()
endforeach()

# The firmware's protocol handlers are the endpoint's alone: a board that calls one is
# rejected by the compiler (it is private), so no board can skip the schema check.
foreach(case 0 1)
  add_executable(compile_fail_handler_case${case} board_calls_handler.cpp)
  target_compile_definitions(compile_fail_handler_case${case} PRIVATE HEADKIT_CASE=${case})
  target_link_libraries(compile_fail_handler_case${case} PRIVATE headkit_firmware)
  if(NOT case EQUAL 0)
    set_target_properties(compile_fail_handler_case${case} PROPERTIES EXCLUDE_FROM_ALL ON)
    add_test(NAME firmware.board_cannot_call_a_handler.case${case}
             COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target compile_fail_handler_case${case})
    set_tests_properties(firmware.board_cannot_call_a_handler.case${case} PROPERTIES
      PASS_REGULAR_EXPRESSION "is private within this context"
      RESOURCE_LOCK build_tree)
  endif()
endforeach()
