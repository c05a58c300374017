# Packaging tests (label `package`): the install tree works for a CMake project outside dlc and
# for the installed programs; the Debian package unpacks and runs. Each works in a fresh
# ${CMAKE_BINARY_DIR}/package_test/<name> and needs a complete build (they install it).
get_property(dlc_package_libraries GLOBAL PROPERTY DLC_LIBRARIES)
list(JOIN dlc_package_libraries " " dlc_package_libraries)
set(dlc_package_common ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${PROJECT_VERSION})

add_test(NAME package_install_and_use
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_and_use.sh ${dlc_package_common}
                 ${CMAKE_COMMAND} ${CMAKE_CXX_COMPILER} "${dlc_package_libraries}")
add_test(NAME package_deb_unpacks_and_runs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deb_unpacks_and_runs.sh ${dlc_package_common}
                 ${CMAKE_CPACK_COMMAND})
set_tests_properties(package_install_and_use package_deb_unpacks_and_runs PROPERTIES
  LABELS package SKIP_RETURN_CODE 77 TIMEOUT 120)
