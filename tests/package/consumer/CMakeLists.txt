# A project outside dlc's tree that uses an installed dlc (tests/package/install_and_use.sh):
#   cmake -S consumer -B b -DCMAKE_PREFIX_PATH=<dlc's install prefix> [-DDLC_EXPECTED_TARGETS=a;b]
cmake_minimum_required(VERSION 3.16)
project(dlc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(dlc 0.1 REQUIRED)
message(STATUS "dlc ${dlc_VERSION} from ${dlc_DIR}; scenarios in ${dlc_SCENARIO_DIR}")

# Every library dlc's build recorded (DLC_LIBRARIES) must be exported as dlc::<name>.
foreach(name ${DLC_EXPECTED_TARGETS} dlc_lcmtypes)
  if(NOT TARGET dlc::${name})
    message(FATAL_ERROR "the installed dlc package has no target dlc::${name}")
  endif()
endforeach()

add_executable(dlc_consumer main.cc)
target_link_libraries(dlc_consumer PRIVATE dlc::dlc_study dlc::dlc_lcmtypes)
