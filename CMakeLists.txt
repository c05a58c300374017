cmake_minimum_required(VERSION 3.16)
project(dlc VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DLC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DLC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(DLC_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang only; instruments every target)" OFF)
include(GNUInstallDirs)  # install destinations (cmake/dlc_install.cmake, lcmtypes/)

# --- third-party (Debian packages; scripts/test installs them) ---------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
# LCM 1.3.1 ships no CMake package config; lcm.pc needs glib's .pc (libglib2.0-dev).
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)  # message authentication
find_program(LCM_GEN lcm-gen REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic)
if(DLC_FUZZ)
  include(cmake/dlc_fuzz.cmake)  # before the rooms: their code is what the fuzzers explore
endif()

# dlc_add_library(NAME SOURCES file... [DEPS target...]): a static library of this project whose
# headers are included as "room/file.h" from the source tree (and from include/ once installed).
function(dlc_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                            $<INSTALL_INTERFACE:include>)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  set_property(GLOBAL APPEND PROPERTY DLC_LIBRARIES ${name})
endfunction()

# dlc_add_program(NAME SOURCES file... [DEPS target...]): an executable in build/bin, with the
# command-line behaviour every program shares (dlc_command_line, cli/command_line.h).
function(dlc_add_program name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} dlc_command_line)
  if(TARGET CLI11::CLI11)
    target_link_libraries(${name} PRIVATE CLI11::CLI11)
  endif()
  set_property(GLOBAL APPEND PROPERTY DLC_PROGRAMS ${name})
endfunction()

# The rooms (docs/architecture.md): models (core, the plant and learning models, run records)
# know nothing of transport; transport and protocol know no model; the endpoints join a model
# to the protocol; the programs join an endpoint to a bus.
# `cmake --install` first builds what it installs and is not built yet (any --target build
# before it): the first install rule, so nothing is installed unless everything is built.
install(CODE "include(\"${CMAKE_BINARY_DIR}/dlc_build_before_install.cmake\")")
add_subdirectory(lcmtypes)      # message definitions (generated C++, Java jar)
add_subdirectory(core)          # trajectories, scenarios, lifted analysis, shared values
add_subdirectory(plot)          # figures drawn in-process (SVG), rasterized on request (PNG)
add_subdirectory(transport)     # the bus interface, in-memory and LCM buses, netns
add_subdirectory(protocol)      # channels, session watch, report wire form, outboxes, wiring
add_subdirectory(plant_server)  # plant models; the plant endpoint and plant_server
add_subdirectory(axis_agent)    # learning models; the agent endpoint and axis_agent
add_subdirectory(coordinator)   # run records; the coordinator endpoint and coordinator
add_subdirectory(cli)           # the in-process study and the dlc command
add_subdirectory(tools)

include(cmake/dlc_model_check.cmake)
dlc_check_models_free_of_transport(dlc_core dlc_plot dlc_learning dlc_plant_models dlc_run_record dlc_study)
include(cmake/dlc_install.cmake)  # install(), dlcConfig.cmake, CPack (DEB)

if(DLC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(DLC_FUZZ)
  add_subdirectory(fuzz)
endif()
if(DLC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
