# dlc_core: trajectories, scenarios, lifted analysis and shared value types.
# Knows Eigen and yaml-cpp; nothing of plants' internals, learning memory or LCM.
file(GLOB DLC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(dlc_core STATIC ${DLC_CORE_SOURCES})
target_link_libraries(dlc_core PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json)
