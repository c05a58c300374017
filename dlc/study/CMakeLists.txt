# dlc_study: the in-process study (prepared once: study.h) and the scenario generator of
# `dlc scenario chain`.
dlc_add_library(dlc_study LAYER study
  SOURCES chain_scenario.cc study.cc
  DEPS dlc_plants dlc_learning dlc_records)
