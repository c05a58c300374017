# coordinator: the repetition state machine (dlc_coordinator), an endpoint knowing nothing of
# dynamics or learning, over LCM, with its journal and results (dlc/records).
dlc_add_library(dlc_coordinator LAYER coordinator SOURCES repetition_coordinator.cc
  serial_worker.cc DEPS dlc_records dlc_protocol Threads::Threads)
dlc_add_program(coordinator LAYER coordinator SOURCES main.cc replay_bus.cc
  DEPS dlc_coordinator dlc_records dlc_scenario dlc_lcm_bus dlc_process_main)
