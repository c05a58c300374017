# dlc_study: the in-process study (prepared once: study.h), the scenario analysis of
# `dlc analyze` (a report value: scenario_analysis.h) and the scenario generator of
# `dlc scenario chain`.
dlc_add_library(dlc_study LAYER study
  SOURCES chain_scenario.cc learning_requirement.cc scenario_analysis.cc study.cc
  DEPS dlc_plants dlc_learning dlc_records nlohmann_json::nlohmann_json)
