# dlc_study: the in-process study and analysis glue (knows plants and agents);
# `dlc`: the command (simulate, analyze, launch).
file(GLOB DLC_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER DLC_STUDY_SOURCES EXCLUDE REGEX ".*/dlc_main\\.cc$")
add_library(dlc_study STATIC ${DLC_STUDY_SOURCES})
target_link_libraries(dlc_study PUBLIC dlc_plant dlc_agent dlc_coordinator dlc_core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dlc_main.cc)
  add_executable(dlc dlc_main.cc)
  target_link_libraries(dlc PRIVATE dlc_study)
  if(TARGET CLI11::CLI11)
    target_link_libraries(dlc PRIVATE CLI11::CLI11)
  endif()
endif()
# dlc launch enters a private network namespace (transport/private_netns.h) when needed.
target_link_libraries(dlc_study PUBLIC dlc_transport)
