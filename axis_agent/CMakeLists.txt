# dlc_agent: learning laws, the axis memory and the agent's protocol endpoint (no LCM).
# Must not depend on dlc_plant: an agent knows only its own axis.
file(GLOB DLC_AGENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER DLC_AGENT_SOURCES EXCLUDE REGEX ".*/main\\.cc$")
add_library(dlc_agent STATIC ${DLC_AGENT_SOURCES})
target_link_libraries(dlc_agent PUBLIC dlc_core dlc_lcmtypes)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
  add_executable(axis_agent main.cc)
  target_link_libraries(axis_agent PRIVATE dlc_agent dlc_transport)
endif()
