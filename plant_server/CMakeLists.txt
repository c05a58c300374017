# dlc_plant_models: the Plant interface and the models (coupled LTI, polar robot), no LCM.
dlc_add_library(dlc_plant_models
  SOURCES coupled_lti_plant.cc ltv_discretization.cc plant.cc plant_registry.cc
          polar_robot_dynamics.cc polar_robot_plant.cc
  DEPS dlc_core)

# dlc_realtime: SCHED_FIFO and locked memory for a plant stepping on a wall clock (no model, no
# LCM: a library of its own so that the tests link it).
dlc_add_library(dlc_realtime SOURCES realtime_scheduling.cc)

# dlc_plant_endpoint: the plant's side of the protocol; plant_server: it over LCM.
dlc_add_library(dlc_plant_endpoint SOURCES plant_endpoint.cc DEPS dlc_plant_models dlc_protocol)
dlc_add_program(plant_server SOURCES main.cc DEPS dlc_plant_endpoint dlc_lcm_bus dlc_process_main
                                                 dlc_realtime)
