# SPDX-License-Identifier: MIT
# The protocol's libFuzzer target: the frame decoder and the schema check on arbitrary
# bytes. Built by the fuzz preset (clang, with the protocol library instrumented through
# its -fsanitize=fuzzer-no-link,address,undefined flags); run by run_fuzz.sh.
add_executable(headkit_fuzz_protocol fuzz_protocol.cpp)
target_link_libraries(headkit_fuzz_protocol PRIVATE headkit_protocol)
target_compile_options(headkit_fuzz_protocol PRIVATE -fsanitize=fuzzer)
target_link_options(headkit_fuzz_protocol PRIVATE -fsanitize=fuzzer,address,undefined)
