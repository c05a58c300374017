# dlc_command_line: what every program does alike on its command line (exit codes, --version,
# --help, one-line errors); CLI11, no LCM; dlc_add_program links it. dlc_process_main: what
# plant_server, axis_agent and coordinator share in main() (their common options, how a run's
# end on a bus is reported).
dlc_add_library(dlc_command_line LAYER app SOURCES command_line.cc DEPS dlc_common)
target_compile_definitions(dlc_command_line PRIVATE DLC_PROJECT_VERSION="${PROJECT_VERSION}")
if(TARGET CLI11::CLI11)
  target_link_libraries(dlc_command_line PUBLIC CLI11::CLI11)
endif()
dlc_add_library(dlc_process_main LAYER app SOURCES process_main.cc
  DEPS dlc_command_line dlc_bus dlc_protocol)
