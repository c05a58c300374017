# dlc_study: the in-process study, simulate and analyze (models only, no LCM).
# dlc_launch: `dlc launch` (processes, the private network namespace, lcm-logger).
# `dlc`: the command; it links no LCM library.
dlc_add_library(dlc_study
  SOURCES analyze_command.cc simulate_command.cc study.cc
  DEPS dlc_plant_models dlc_learning dlc_run_record dlc_core)
dlc_add_library(dlc_launch SOURCES launch_command.cc DEPS dlc_study dlc_netns dlc_protocol)
dlc_add_program(dlc SOURCES dlc_main.cc DEPS dlc_study dlc_launch)
