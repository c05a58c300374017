# -DDLC_FUZZ=ON: every target gets libFuzzer's coverage instrumentation, so that the harnesses
# of fuzz/ (linked with -fsanitize=fuzzer) are guided through the code they reach. The
# instrumentation's callbacks have weak defaults in the sanitizer runtimes, so the other programs
# and the tests of such a build link and run as usual. Pair it with ASan/UBSan in
# CMAKE_CXX_FLAGS, as scripts/fuzz_and_sanitize does.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "DLC_FUZZ=ON needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                      "configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang "
                      "(Debian: clang libclang-rt-14-dev), or use scripts/fuzz_and_sanitize")
endif()
add_compile_options(-fsanitize=fuzzer-no-link)
