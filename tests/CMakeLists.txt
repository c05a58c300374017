# Every tests/*_test.cc is one GoogleTest program linked against all dlc libraries.
include(GoogleTest)
set(DLC_TEST_LIBRARIES dlc_study dlc_launch dlc_plant_endpoint dlc_agent_endpoint dlc_coordinator
                       dlc_lcm_bus dlc_netns dlc_process_main dlc_realtime)
file(GLOB DLC_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(test_source ${DLC_UNIT_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_link_libraries(${test_name} PRIVATE ${DLC_TEST_LIBRARIES} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${test_name} PRIVATE
    DLC_SOURCE_DIR="${CMAKE_SOURCE_DIR}" DLC_BINARY_DIR="${CMAKE_BINARY_DIR}"
    DLC_PROJECT_VERSION="${PROJECT_VERSION}")
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)
endforeach()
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
