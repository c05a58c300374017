# dlc, the command. dlc_commands: simulate, analyze, split, plot and scenario on the in-process
# study (models only, no LCM). dlc_launch: `dlc launch`: its plan (launch_plan.h), the
# processes started and watched (launched_processes.h: child processes, the lcm-logger
# recorder), LCM URLs, the private network namespace; `dlc keys`, the key set it hands out.
# `dlc` links no LCM library.
dlc_add_library(dlc_commands LAYER cli
  SOURCES analyze_command.cc plot_command.cc scenario_command.cc simulate_command.cc
          split_command.cc
  DEPS dlc_study nlohmann_json::nlohmann_json)
dlc_add_library(dlc_launch LAYER cli
  SOURCES child_process.cc keys_command.cc launch_command.cc launch_plan.cc launched_processes.cc
          lcm_recorder.cc lcm_url.cc replay_command.cc spy_command.cc watch_command.cc
  DEPS dlc_commands dlc_netns dlc_protocol dlc_command_line)
dlc_add_program(dlc LAYER cli SOURCES dlc_main.cc DEPS dlc_commands dlc_launch)
# `dlc watch`: its view (watch_board.h, no LCM) and its program, dlc_watch, which `dlc watch`
# runs: the one program of this folder that links LCM.
dlc_add_library(dlc_watch_board LAYER cli SOURCES watch_board.cc DEPS dlc_lcmtypes dlc_protocol)
dlc_add_program(dlc_watch LAYER cli SOURCES watch_main.cc
  DEPS dlc_watch_board dlc_launch dlc_netns dlc_lcm_bus dlc_auth dlc_command_line)
