# dlc_study: the in-process study (prepared once: study.h), simulate and analyze, the scenario
# generator of `dlc scenario chain` (models only, no LCM). dlc_launch: `dlc launch`: child
# processes, the lcm-logger recorder, LCM URLs, the private network namespace; `dlc keys`, the
# key set it hands out. `dlc`: the command; it links no LCM library. dlc_command_line: what
# every program does alike on its command line (exit codes, --version, --help, one-line errors);
# CLI11, no LCM; dlc_add_program links it.
dlc_add_library(dlc_command_line SOURCES command_line.cc)
target_compile_definitions(dlc_command_line PRIVATE DLC_PROJECT_VERSION="${PROJECT_VERSION}")
if(TARGET CLI11::CLI11)
  target_link_libraries(dlc_command_line PUBLIC CLI11::CLI11)
endif()
# dlc_process_main: what plant_server, axis_agent and coordinator share in main() (their common
# options, how a run's end on a bus is reported).
dlc_add_library(dlc_process_main SOURCES process_main.cc DEPS dlc_command_line dlc_bus dlc_protocol)
dlc_add_library(dlc_study
  SOURCES analyze_command.cc chain_scenario.cc plot_command.cc scenario_command.cc simulate_command.cc
          split_command.cc study.cc
  DEPS dlc_plant_models dlc_learning dlc_run_record dlc_core)
dlc_add_library(dlc_launch
  SOURCES child_process.cc keys_command.cc launch_command.cc lcm_recorder.cc lcm_url.cc
  DEPS dlc_study dlc_netns dlc_protocol dlc_coordinator)
dlc_add_program(dlc SOURCES dlc_main.cc DEPS dlc_study dlc_launch)
