# Message definitions (package dlc). C++ headers are generated at build time into
# ${CMAKE_BINARY_DIR}/lcmtypes_gen/dlc/*.hpp; with a JDK present, a jar for lcm-spy is built
# at ${CMAKE_BINARY_DIR}/lcmtypes.jar.
file(GLOB DLC_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(DLC_LCM_GEN_DIR ${CMAKE_BINARY_DIR}/lcmtypes_gen)
set(DLC_LCM_HEADERS)
foreach(lcm_file ${DLC_LCM_FILES})
  get_filename_component(type_name ${lcm_file} NAME_WE)
  list(APPEND DLC_LCM_HEADERS ${DLC_LCM_GEN_DIR}/dlc/${type_name}.hpp)
endforeach()
add_custom_command(
  OUTPUT ${DLC_LCM_HEADERS}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${DLC_LCM_GEN_DIR} ${DLC_LCM_FILES}
  DEPENDS ${DLC_LCM_FILES}
  COMMENT "lcm-gen --cpp: dlc message types")
add_custom_target(dlc_lcmtypes_cpp DEPENDS ${DLC_LCM_HEADERS})
set(DLC_LCM_HEADERS ${DLC_LCM_HEADERS} PARENT_SCOPE)  # built before install (dlc_install.cmake)
add_library(dlc_lcmtypes INTERFACE)
dlc_set_layer(dlc_lcmtypes lcmtypes)
add_dependencies(dlc_lcmtypes dlc_lcmtypes_cpp)
target_include_directories(dlc_lcmtypes SYSTEM INTERFACE
  $<BUILD_INTERFACE:${DLC_LCM_GEN_DIR}> "$<BUILD_INTERFACE:${LCM_INCLUDE_DIRS}>")
# Installed: the headers are in include/dlc/, and LCM's include dirs are those of the consumer's
# PkgConfig::LCM (dlcConfig.cmake makes it with pkg_check_modules). An imported target's include
# dirs are system include dirs anyway.
target_include_directories(dlc_lcmtypes INTERFACE
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  $<INSTALL_INTERFACE:$<TARGET_PROPERTY:PkgConfig::LCM,INTERFACE_INCLUDE_DIRECTORIES>>)
# lcm_coretypes.h (1.3.1) decodes doubles through an int64_t*: with strict aliasing, inlined
# decodes were seen to read 0.0 at -O3. Every user of the generated types gets the safe rule.
target_compile_options(dlc_lcmtypes INTERFACE -fno-strict-aliasing)

# Java classes for lcm-spy.
find_package(Java COMPONENTS Development QUIET)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java /usr/local/share/java)
if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND LCM_JAR)
  set(DLC_JAVA_DIR ${CMAKE_BINARY_DIR}/lcmtypes_java)
  set(DLC_JAR ${CMAKE_BINARY_DIR}/lcmtypes.jar)
  add_custom_command(
    OUTPUT ${DLC_JAR}
    COMMAND ${CMAKE_COMMAND} -E remove_directory ${DLC_JAVA_DIR}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${DLC_JAVA_DIR}/src ${DLC_JAVA_DIR}/classes
    COMMAND ${LCM_GEN} --java --jpath ${DLC_JAVA_DIR}/src ${DLC_LCM_FILES}
    COMMAND sh -c "${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${DLC_JAVA_DIR}/classes ${DLC_JAVA_DIR}/src/dlc/*.java"
    COMMAND ${Java_JAR_EXECUTABLE} cf ${DLC_JAR} -C ${DLC_JAVA_DIR}/classes .
    DEPENDS ${DLC_LCM_FILES}
    COMMENT "lcm-gen --java: lcmtypes.jar for lcm-spy")
  add_custom_target(dlc_lcmtypes_jar ALL DEPENDS ${DLC_JAR})
  set(DLC_JAR ${DLC_JAR} PARENT_SCOPE)  # for the integration tests (lcm-spy)
else()
  message(STATUS "No JDK or lcm.jar: lcmtypes.jar (for lcm-spy) is not built")
endif()

# Installed: the generated C++ headers in include/dlc/ (as the sources include them, "dlc/x.hpp"),
# the definitions in share/dlc/lcmtypes/, the jar in share/java/dlc-lcmtypes.jar.
install(FILES ${DLC_LCM_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dlc)
install(FILES ${DLC_LCM_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/dlc/lcmtypes)
if(TARGET dlc_lcmtypes_jar)
  install(FILES ${CMAKE_BINARY_DIR}/lcmtypes.jar DESTINATION ${CMAKE_INSTALL_DATADIR}/java
          RENAME dlc-lcmtypes.jar)
endif()
