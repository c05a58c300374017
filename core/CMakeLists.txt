# dlc_core: trajectories, scenarios, lifted analysis and shared value types.
# Knows Eigen and yaml-cpp; nothing of plants' internals, learning memory or LCM.
dlc_add_library(dlc_core
  SOURCES lifted_analysis.cc output_kind.cc scenario.cc text_format.cc trajectory.cc
  DEPS Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json)
