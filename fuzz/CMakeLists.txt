# libFuzzer harnesses (-DDLC_FUZZ=ON, clang; cmake/dlc_fuzz.cmake instruments every target).
# scripts/fuzz_and_sanitize builds and runs them with ASan and UBSan. Each endpoint harness
# plays a script of raw datagrams (datagram_script.h) through the real receive path; the seed
# corpus of those is written by dlc_fuzz_seeds from today's generated encoders, and
# corpus/<name>/ keeps only the scenario and run-folder seeds and crash regressions.
# Not dlc_add_library: nothing here is installed.
add_library(dlc_fuzz_support STATIC datagram_script.cc fuzz_run.cc rogue_sender.cc)
target_include_directories(dlc_fuzz_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dlc_fuzz_support PUBLIC dlc_commands dlc_plant_endpoint dlc_agent_endpoint
                                              dlc_coordinator)
target_compile_definitions(dlc_fuzz_support PRIVATE DLC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

foreach(name plant_endpoint agent_endpoint repetition_coordinator scenario run_folder)
  add_executable(${name}_fuzzer ${name}_fuzzer.cc)
  target_link_libraries(${name}_fuzzer PRIVATE dlc_fuzz_support)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()

add_executable(dlc_fuzz_seeds seed_writer.cc)
target_link_libraries(dlc_fuzz_seeds PRIVATE dlc_fuzz_support)

if(DLC_BUILD_TESTS)
  include(GoogleTest)
  add_executable(datagram_script_test datagram_script_test.cc)
  target_link_libraries(datagram_script_test PRIVATE dlc_fuzz_support GTest::gtest GTest::gtest_main)
  gtest_discover_tests(datagram_script_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
endif()
