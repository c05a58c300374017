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

# --- third-party (Debian packages; scripts/test installs them) ---------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
# LCM 1.3.1 ships no CMake package config; lcm.pc needs glib's .pc (libglib2.0-dev).
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_program(LCM_GEN lcm-gen REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic)

include_directories(${CMAKE_SOURCE_DIR})

add_subdirectory(lcmtypes)
add_subdirectory(core)
add_subdirectory(plant_server)
add_subdirectory(axis_agent)
add_subdirectory(coordinator)
add_subdirectory(transport)
add_subdirectory(cli)
add_subdirectory(tools)

if(DLC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(DLC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
