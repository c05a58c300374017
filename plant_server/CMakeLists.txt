# plant_server: the plant's side of the protocol (dlc_plant_endpoint) over LCM, stepping a model
# of dlc/plants. dlc_realtime: SCHED_FIFO and locked memory for a plant stepping on a wall clock
# (a library of its own so that the tests link it).
dlc_add_library(dlc_realtime LAYER plant_server SOURCES realtime_scheduling.cc)
dlc_add_library(dlc_plant_endpoint LAYER plant_server SOURCES plant_endpoint.cc repetition_tape.cc
  DEPS dlc_plants dlc_protocol)
dlc_add_program(plant_server LAYER plant_server SOURCES main.cc
  DEPS dlc_plant_endpoint dlc_lcm_bus dlc_process_main dlc_realtime)
