# Every bench/*_bench.cc is one Google Benchmark program in build/bin.
file(GLOB DLC_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(bench_source ${DLC_BENCHES})
  get_filename_component(bench_name ${bench_source} NAME_WE)
  add_executable(${bench_name} ${bench_source})
  target_link_libraries(${bench_name} PRIVATE dlc_commands dlc_coordinator dlc_plant_endpoint
                        dlc_agent_endpoint dlc_lcm_bus dlc_netns dlc_process_main
                        benchmark::benchmark)
  target_include_directories(${bench_name} PRIVATE ${PROJECT_SOURCE_DIR})  # bench/*.h
  target_compile_definitions(${bench_name} PRIVATE DLC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
