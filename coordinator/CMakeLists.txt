# dlc_coordinator: the repetition state machine and result collection (CSV, plots). It links
# dlc_agent only for the report type and its wire form (axis_agent/report_message.h).
file(GLOB DLC_COORDINATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER DLC_COORDINATOR_SOURCES EXCLUDE REGEX ".*/main\\.cc$")
add_library(dlc_coordinator STATIC ${DLC_COORDINATOR_SOURCES})
target_link_libraries(dlc_coordinator PUBLIC dlc_agent dlc_core dlc_lcmtypes)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
  add_executable(coordinator main.cc)
  target_link_libraries(coordinator PRIVATE dlc_coordinator dlc_transport)
endif()
