# A project that uses dlc's layering functions (cmake/dlc_layers.cmake) on dlc's own table and
# sources, for tests/build/layering_check_can_fail.sh. With -DDLC_FIXTURE_ARROW=up, a common
# library links a scenario library: configuring must stop, naming both layers. With
# -DDLC_FIXTURE_ARROW=down, scenario links common: it configures.
cmake_minimum_required(VERSION 3.16)
project(dlc_layering_fixture LANGUAGES CXX)
set(DLC_LAYERS_SOURCE_DIR ${DLC_SOURCE_DIR})
include(${DLC_SOURCE_DIR}/cmake/dlc_layers.cmake)
set(common_source ${DLC_SOURCE_DIR}/dlc/common/text_buffer.cc)
set(scenario_source ${DLC_SOURCE_DIR}/dlc/scenario/trajectory.cc)
if(DLC_FIXTURE_ARROW STREQUAL "up")
  dlc_add_library(fixture_scenario LAYER scenario SOURCES ${scenario_source})
  dlc_add_library(fixture_common LAYER common SOURCES ${common_source} DEPS fixture_scenario)
elseif(DLC_FIXTURE_ARROW STREQUAL "down")
  dlc_add_library(fixture_common LAYER common SOURCES ${common_source})
  dlc_add_library(fixture_scenario LAYER scenario SOURCES ${scenario_source} DEPS fixture_common)
else()
  message(FATAL_ERROR "set DLC_FIXTURE_ARROW to up or down")
endif()
