# axis_agent: one agent's side of the protocol (dlc_agent_endpoint) over LCM, learning with a law
# of dlc/learning.
dlc_add_library(dlc_agent_endpoint LAYER axis_agent SOURCES agent_endpoint.cc
  DEPS dlc_learning dlc_protocol)
dlc_add_program(axis_agent LAYER axis_agent SOURCES main.cc
  DEPS dlc_agent_endpoint dlc_lcm_bus dlc_process_main)
