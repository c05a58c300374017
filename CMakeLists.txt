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
include(cmake/dlc_mujoco.cmake)  # MuJoCo::mujoco, for plant.type: mujoco
if(NOT TARGET MuJoCo::mujoco)
  message(FATAL_ERROR "MuJoCo not found (mujoco/mujoco.h, libmujoco.so): apt-get install "
                      "libmujoco-dev (scripts/install_deps installs it)")
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(DLC_FUZZ)
  include(cmake/dlc_fuzz.cmake)  # before the rooms: their code is what the fuzzers explore
endif()

# The layers and programs (cmake/dlc_layers.txt, docs/architecture.md): every arrow points down,
# and dlc_add_library / dlc_add_program (cmake/dlc_layers.cmake) refuse any other.
include(cmake/dlc_layers.cmake)
# `cmake --install` first builds what it installs and is not built yet (any --target build
# before it): the first install rule, so nothing is installed unless everything is built.
install(CODE "include(\"${CMAKE_BINARY_DIR}/dlc_build_before_install.cmake\")")
foreach(layer ${DLC_LAYERS})
  add_subdirectory(${DLC_LAYER_${layer}_FOLDER})
endforeach()
add_subdirectory(tools)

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
