# Installation and packaging (included by the top-level CMakeLists.txt after every room):
#   bin/                     the programs (dlc, plant_server, axis_agent, coordinator; nfqueue_delay)
#   lib/                     every dlc library (static), exported as dlc::<name> (dlcTargets)
#   lib/cmake/dlc/           dlcConfig.cmake, dlcConfigVersion.cmake, dlcTargets*.cmake
#   include/<room>/*.h       the rooms' headers, included as "room/file.h" as in the source tree
#   include/dlc/*.hpp        the generated LCM types (lcmtypes/CMakeLists.txt)
#   share/dlc/lcmtypes/      the .lcm definitions; share/java/dlc-lcmtypes.jar (with a JDK)
#   share/dlc/scenarios/     the scenarios (and any trajectory CSVs next to them)
#   share/doc/dlc/           paper-spec.md, README.md, LICENSE, CITATION.cff
# `cpack -G DEB` in the build directory makes dlc_<version>_<arch>.deb with prefix /usr.
include(CMakePackageConfigHelpers)

set(DLC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/dlc)

get_property(dlc_programs GLOBAL PROPERTY DLC_PROGRAMS)
if(TARGET nfqueue_delay)
  list(APPEND dlc_programs nfqueue_delay)
endif()
install(TARGETS ${dlc_programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

get_property(dlc_libraries GLOBAL PROPERTY DLC_LIBRARIES)
install(TARGETS ${dlc_libraries} dlc_lcmtypes
        EXPORT dlcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT dlcTargets NAMESPACE dlc:: DESTINATION ${DLC_INSTALL_CMAKEDIR})

foreach(room core plot transport protocol plant_server axis_agent coordinator cli)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${room}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${room}
          FILES_MATCHING PATTERN "*.h")
endforeach()

install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dlc/scenarios
        FILES_MATCHING PATTERN "*.yaml" PATTERN "*.csv")
install(FILES ${PROJECT_SOURCE_DIR}/docs/paper-spec.md ${PROJECT_SOURCE_DIR}/README.md
              ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/CITATION.cff
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

# dlcConfig.cmake finds what the exported targets name (Eigen3::Eigen, yaml-cpp,
# nlohmann_json::nlohmann_json, Threads::Threads, Boost::headers, CLI11::CLI11 when dlc was
# built with it, PkgConfig::LCM) before it includes dlcTargets.cmake.
if(TARGET CLI11::CLI11)
  set(DLC_CONFIG_NEEDS_CLI11 ON)
else()
  set(DLC_CONFIG_NEEDS_CLI11 OFF)
endif()
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/dlcConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/dlcConfig.cmake
                              INSTALL_DESTINATION ${DLC_INSTALL_CMAKEDIR}
                              PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dlcConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dlcConfig.cmake ${PROJECT_BINARY_DIR}/dlcConfigVersion.cmake
        DESTINATION ${DLC_INSTALL_CMAKEDIR})

# --- CPack: one Debian package, dlc --------------------------------------------------------------
# Depends: the packages of the shared libraries the programs link (readelf -d build/bin/* and
# dpkg -S; tests/package/deb_unpacks_and_runs.sh checks every one is named). The plots are drawn
# in-process (SVG); librsvg2-bin's rsvg-convert, recommended, rasterizes them for
# plots.format: png. The headers, static libraries and CMake package are in the
# same package; building against them needs the -dev packages in Suggests.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME dlc)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "dlc")
set(CPACK_PACKAGE_CONTACT "dlc maintainers <dlc-maintainers@example.org>")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "dlc maintainers <dlc-maintainers@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "physically decentralized iterative learning control over LCM")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "physically decentralized iterative learning control over LCM
 dlc runs the decentralized learning control studies of the paper 'Linear decentralized
 learning control for the robot moving on the horizontal plane' in one process (dlc simulate),
 analyzes them (dlc analyze) and runs them as separate processes sharing only LCM messages
 (dlc launch: plant_server, one axis_agent per axis, coordinator). The example scenarios are in
 /usr/share/dlc/scenarios; the libraries, headers and CMake package (find_package(dlc)) are
 included.")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
# (GLIBC_2.34 and GLIBCXX_3.4.29 are the newest symbol versions they use: objdump -T.)
set(dlc_deb_depends "libc6 (>= 2.34)" "libstdc++6 (>= 11)" "libgcc-s1 (>= 3.0)" "liblcm1 (>= 1.3.1)"
                    "libyaml-cpp0.7 (>= 0.7.0)" "libsodium23 (>= 1.0.18)")
if(TARGET nfqueue_delay)
  list(APPEND dlc_deb_depends "libnetfilter-queue1 (>= 1.0)")
endif()
list(JOIN dlc_deb_depends ", " CPACK_DEBIAN_PACKAGE_DEPENDS)
# lcm-logger, for dlc launch --lcm-log; rsvg-convert, for plots.format: png.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "liblcm-bin, librsvg2-bin")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
    "liblcm-dev, libglib2.0-dev, libeigen3-dev, libyaml-cpp-dev, nlohmann-json3-dev, libboost-dev, libcli11-dev, libsodium-dev, pkg-config, liblcm-java")
include(CPack)
