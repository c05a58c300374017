# Unit and in-process tests, one GoogleTest program per tests/<layer>/<name>_test.cc, in the
# folder of the layer (or program, or `system` for the whole protocol in one process) it tests.
#
#   dlc_add_test(<layer>/<name>_test [DEPS target...])   (dlc targets and third-party ones)
#
# A test program links only the dlc targets it names, and sees only their headers (each layer's
# include root, cmake/dlc_layers.cmake) and tests/ (its support headers, tests/support/): an
# include of a layer it does not name fails to compile. Every *_test.cc must be listed here.
include(GoogleTest)
set(DLC_TESTS_INCLUDE_ROOT ${CMAKE_BINARY_DIR}/layer_include/tests)
if(NOT IS_SYMLINK ${DLC_TESTS_INCLUDE_ROOT}/tests)
  file(MAKE_DIRECTORY ${DLC_TESTS_INCLUDE_ROOT})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${DLC_TESTS_INCLUDE_ROOT}/tests SYMBOLIC)
endif()
set(DLC_REGISTERED_TESTS)
function(dlc_add_test path)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  get_filename_component(test_name ${path} NAME)
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/${path}.cc)
  if(NOT EXISTS ${source})
    message(FATAL_ERROR "dlc_add_test(${path}): no ${source}")
  endif()
  foreach(dep ${ARG_DEPS})
    get_property(layer GLOBAL PROPERTY DLC_LAYER_OF_${dep})
    if(NOT layer AND dep MATCHES "^dlc_")
      message(FATAL_ERROR "dlc_add_test(${path}): ${dep} is not a dlc target")
    endif()
  endforeach()
  add_executable(${test_name} ${source})
  target_include_directories(${test_name} PRIVATE ${DLC_TESTS_INCLUDE_ROOT})
  target_link_libraries(${test_name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${test_name} PRIVATE
    DLC_SOURCE_DIR="${CMAKE_SOURCE_DIR}" DLC_BINARY_DIR="${CMAKE_BINARY_DIR}"
    DLC_PROJECT_VERSION="${PROJECT_VERSION}")
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)
  set(DLC_REGISTERED_TESTS ${DLC_REGISTERED_TESTS} ${source} PARENT_SCOPE)
endfunction()

dlc_add_test(analysis/eigenvalue_tracks_test DEPS dlc_analysis)
dlc_add_test(analysis/learning_forecast_test DEPS dlc_analysis dlc_learning dlc_study dlc_scenario)
dlc_add_test(analysis/lifted_analysis_test DEPS dlc_analysis)
dlc_add_test(analysis/matrix_free_lifted_test DEPS dlc_analysis dlc_learning dlc_study)
dlc_add_test(analysis/reducible_spectral_radius_test DEPS dlc_analysis)
dlc_add_test(analysis/zero_phase_filter_test DEPS dlc_analysis)
dlc_add_test(axis_agent/agent_endpoint_modes_test DEPS dlc_agent_endpoint dlc_learning dlc_study
  dlc_protocol dlc_lcmtypes)
dlc_add_test(axis_agent/agent_endpoint_test DEPS dlc_agent_endpoint dlc_learning dlc_scenario
  dlc_protocol dlc_lcmtypes)
dlc_add_test(axis_agent/agent_state_machine_test DEPS dlc_agent_endpoint dlc_learning
  dlc_scenario dlc_protocol dlc_lcmtypes)
dlc_add_test(cli/analyze_command_test DEPS dlc_commands dlc_study)
dlc_add_test(cli/citation_test DEPS yaml-cpp)
dlc_add_test(cli/dlc_cli_test DEPS dlc_protocol)
dlc_add_test(cli/lcm_url_test DEPS dlc_launch)
dlc_add_test(cli/launch_plan_test DEPS dlc_launch dlc_records)
dlc_add_test(cli/launched_processes_test DEPS dlc_launch dlc_storage)
dlc_add_test(cli/watch_board_test DEPS dlc_watch_board)
dlc_add_test(common/axis_label_test DEPS dlc_common dlc_study dlc_records dlc_scenario)
dlc_add_test(common/lateness_stats_test DEPS dlc_common)
dlc_add_test(common/run_limits_test DEPS dlc_common dlc_study dlc_scenario)
dlc_add_test(common/formatted_vector_cache_test DEPS dlc_common)
dlc_add_test(common/text_buffer_test DEPS dlc_common)
dlc_add_test(coordinator/repetition_coordinator_test DEPS dlc_coordinator dlc_agent_endpoint
  dlc_learning dlc_study dlc_common dlc_plant_endpoint dlc_protocol dlc_bus dlc_records dlc_storage
  dlc_plants)
dlc_add_test(coordinator/serial_worker_test DEPS dlc_coordinator)
dlc_add_test(learning/axis_learner_test DEPS dlc_learning)
dlc_add_test(learning/axis_memory_test DEPS dlc_learning)
dlc_add_test(learning/input_influence_identification_test DEPS dlc_learning)
dlc_add_test(learning/learning_law_test DEPS dlc_learning)
dlc_add_test(learning/pd_lead_norm_optimal_test DEPS dlc_learning)
dlc_add_test(learning/q_filtered_learner_test DEPS dlc_learning)
dlc_add_test(plant_server/plant_endpoint_modes_test DEPS dlc_plant_endpoint dlc_plants dlc_protocol
  dlc_lcmtypes)
dlc_add_test(plant_server/plant_endpoint_test DEPS dlc_plant_endpoint dlc_scenario dlc_plants
  dlc_protocol dlc_lcmtypes)
dlc_add_test(plant_server/realtime_scheduling_test DEPS dlc_realtime)
dlc_add_test(plants/coupled_lti_plant_test DEPS dlc_plants dlc_scenario)
dlc_add_test(plants/plant_registry_test DEPS dlc_plants dlc_scenario)
dlc_add_test(plants/plant_noise_test DEPS dlc_plants)
dlc_add_test(plants/plant_imperfections_test DEPS dlc_plants dlc_scenario)
dlc_add_test(plants/mujoco_plant_test DEPS dlc_scenario dlc_plants)
dlc_add_test(plants/mujoco_transition_fd_test DEPS MuJoCo::mujoco)
dlc_add_test(plants/polar_robot_test DEPS dlc_scenario dlc_plants)
dlc_add_test(plot/svg_figure_test DEPS dlc_plot)
dlc_add_test(protocol/admission_test DEPS dlc_protocol)
dlc_add_test(protocol/coordinator_census_test DEPS dlc_protocol)
dlc_add_test(protocol/coordinator_watch_test DEPS dlc_protocol)
dlc_add_test(protocol/key_set_test DEPS dlc_protocol)
dlc_add_test(protocol/protocol_vectors_test DEPS dlc_protocol dlc_auth dlc_lcmtypes)
dlc_add_test(records/run_folder_test DEPS dlc_records)
dlc_add_test(records/run_journal_test DEPS dlc_records dlc_coordinator)
dlc_add_test(records/run_record_test DEPS dlc_records dlc_storage dlc_plot)
dlc_add_test(records/run_comparison_test DEPS dlc_records dlc_plot)
dlc_add_test(scenario/learning_rules_test DEPS dlc_scenario dlc_learning)
dlc_add_test(scenario/imperfection_keys_test DEPS dlc_scenario)
dlc_add_test(scenario/mujoco_type_test DEPS dlc_scenario)
dlc_add_test(scenario/mjcf_dependencies_test DEPS dlc_scenario)
dlc_add_test(scenario/plant_types_test DEPS dlc_scenario)
dlc_add_test(scenario/process_config_test DEPS dlc_scenario dlc_learning dlc_study)
dlc_add_test(scenario/q_filter_spec_test DEPS dlc_scenario)
dlc_add_test(scenario/scenario_test DEPS dlc_scenario)
dlc_add_test(scenario/trajectory_test DEPS dlc_scenario)
dlc_add_test(storage/durable_file_test DEPS dlc_storage dlc_learning)
dlc_add_test(storage/folder_lock_test DEPS dlc_storage)
dlc_add_test(storage/hex_float_test DEPS dlc_storage)
dlc_add_test(storage/record_format_test DEPS dlc_storage)
dlc_add_test(storage/slotted_file_test DEPS dlc_storage)
dlc_add_test(study/chain_scenario_test DEPS dlc_study dlc_scenario dlc_plants)
dlc_add_test(study/learning_requirement_test DEPS dlc_study dlc_analysis dlc_learning dlc_scenario)
dlc_add_test(study/saturation_test DEPS dlc_study dlc_learning dlc_scenario dlc_plants)
dlc_add_test(study/study_test DEPS dlc_study dlc_plants)
dlc_add_test(study/learning_laws_study_test DEPS dlc_study dlc_plants)
dlc_add_test(study/identification_study_test DEPS dlc_study dlc_plants)
dlc_add_test(system/crash_windows_test DEPS dlc_agent_endpoint dlc_learning dlc_study
  dlc_coordinator dlc_records dlc_storage dlc_plant_endpoint dlc_plants dlc_protocol dlc_bus)
dlc_add_test(system/state_tables_test DEPS dlc_agent_endpoint dlc_plant_endpoint dlc_coordinator
  dlc_learning dlc_plants dlc_protocol dlc_lcmtypes)
dlc_add_test(system/protocol_modes_test DEPS dlc_learning dlc_common dlc_agent_endpoint dlc_study
  dlc_coordinator dlc_records dlc_storage dlc_plant_endpoint dlc_plants dlc_protocol dlc_bus)
dlc_add_test(transport/authenticating_bus_test DEPS dlc_auth dlc_lcmtypes dlc_protocol dlc_bus
  dlc_lcm_bus dlc_agent_endpoint dlc_learning dlc_study dlc_coordinator dlc_records dlc_storage
  dlc_plant_endpoint dlc_plants)
dlc_add_test(transport/in_memory_bus_test DEPS dlc_bus dlc_lcmtypes dlc_lcm_bus)
dlc_add_test(transport/lcm_log_bus_test DEPS dlc_lcm_bus dlc_lcmtypes dlc_bus)
dlc_add_test(transport/timer_queue_test DEPS dlc_bus)
dlc_add_test(transport/lcm_bus_test DEPS dlc_lcm_bus dlc_lcmtypes dlc_protocol dlc_bus dlc_netns)
dlc_add_test(transport/wire_bounds_test DEPS dlc_lcm_bus dlc_protocol dlc_bus)

file(GLOB DLC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*_test.cc)
foreach(source ${DLC_TEST_SOURCES})
  if(NOT source IN_LIST DLC_REGISTERED_TESTS AND NOT source MATCHES "/(integration|package|build)/")
    message(FATAL_ERROR "${source} is not built: add dlc_add_test(...) for it to tests/CMakeLists.txt")
  endif()
endforeach()

# What the integration and package tests' programs link (every dlc target they may use).
set(DLC_TEST_LIBRARIES dlc_commands dlc_launch dlc_plant_endpoint dlc_agent_endpoint
                       dlc_coordinator dlc_lcm_bus dlc_netns dlc_process_main dlc_realtime)
add_subdirectory(package)  # label package: install tree, find_package(dlc), the .deb
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()

# Build-level checks.
add_test(NAME models_have_no_lcm
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/build/models_have_no_lcm.sh ${CMAKE_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR})
set_tests_properties(models_have_no_lcm PROPERTIES LABELS build TIMEOUT 60)
add_test(NAME compare_errors_self_test
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/build/compare_errors_self_test.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(compare_errors_self_test PROPERTIES LABELS build TIMEOUT 60)
add_test(NAME docs_links_resolve
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/build/docs_links_resolve.py ${CMAKE_SOURCE_DIR})
set_tests_properties(docs_links_resolve PROPERTIES LABELS build TIMEOUT 60)
add_test(NAME docs_links_resolve_self_test
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/build/docs_links_resolve_self_test.sh)
set_tests_properties(docs_links_resolve_self_test PROPERTIES LABELS build TIMEOUT 60)
add_test(NAME readme_is_a_landing_page
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/build/readme_is_a_landing_page.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(readme_is_a_landing_page PROPERTIES LABELS build TIMEOUT 60)
# The layering check can fail (tests/build/layering/): two targets outside `all`, one of the
# common layer including a scenario header (must not compile), and its control.
foreach(fixture upward_include allowed_include)
  add_library(layering_fixture_${fixture} OBJECT EXCLUDE_FROM_ALL
              ${CMAKE_CURRENT_SOURCE_DIR}/build/layering/${fixture}.cc)
  target_link_libraries(layering_fixture_${fixture} PRIVATE dlc_common)
endforeach()
add_test(NAME layering_check_can_fail
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/build/layering_check_can_fail.sh ${CMAKE_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR})
set_tests_properties(layering_check_can_fail PROPERTIES LABELS build TIMEOUT 120)
# The API reference (scripts/api_docs, docs/api/Doxyfile): every public member of an installed
# header documented, no warning; and the check can fail (a fixture header with undocumented
# members). Both are skipped (77) only when doxygen is not installed.
add_test(NAME api_reference_has_no_warnings
         COMMAND ${CMAKE_SOURCE_DIR}/scripts/api_docs --out ${CMAKE_BINARY_DIR}/api_docs
                 --lcmtypes ${CMAKE_BINARY_DIR}/lcmtypes_gen/dlc)
set_tests_properties(api_reference_has_no_warnings PROPERTIES LABELS build TIMEOUT 120
                     SKIP_RETURN_CODE 77)
add_test(NAME api_docs_fails_on_undocumented
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/build/api_docs_fails_on_undocumented.sh)
set_tests_properties(api_docs_fails_on_undocumented PROPERTIES LABELS build TIMEOUT 120
                     SKIP_RETURN_CODE 77)
add_test(NAME layers_table_is_documented
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/build/layers_table_is_documented.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(layers_table_is_documented PROPERTIES LABELS build TIMEOUT 60)
add_test(NAME state_machines_are_documented
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/build/state_machines_are_documented.sh
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(state_machines_are_documented PROPERTIES LABELS build TIMEOUT 60)
