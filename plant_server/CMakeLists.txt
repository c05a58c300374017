# dlc_plant: the plant interface and models, and the plant's protocol endpoint (no LCM).
file(GLOB DLC_PLANT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER DLC_PLANT_SOURCES EXCLUDE REGEX ".*/main\\.cc$")
add_library(dlc_plant STATIC ${DLC_PLANT_SOURCES})
target_link_libraries(dlc_plant PUBLIC dlc_core dlc_lcmtypes)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
  add_executable(plant_server main.cc)
  target_link_libraries(plant_server PRIVATE dlc_plant dlc_transport)
endif()
