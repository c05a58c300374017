# axis_agent: one agent's side of the protocol (dlc_agent_endpoint: its state machine, and one
# object per protocol mode) over LCM, learning with a law of dlc/learning.
dlc_add_library(dlc_agent_endpoint LAYER axis_agent
  SOURCES agent_core.cc agent_endpoint.cc agent_mode.cc batch_agent_mode.cc
          lockstep_agent_mode.cc played_agent_mode.cc realtime_agent_mode.cc
  DEPS dlc_learning dlc_protocol)
dlc_add_program(axis_agent LAYER axis_agent SOURCES main.cc
  DEPS dlc_agent_endpoint dlc_lcm_bus dlc_process_main)
