# dlc_learning: learning laws, the axis learner and its memory (no LCM). Must not depend on the
# plant models: an agent knows only its own axis.
dlc_add_library(dlc_learning
  SOURCES agent_file.cc agent_store.cc axis_learner.cc axis_memory.cc learning_law.cc
  DEPS dlc_core)

# dlc_agent_endpoint: one agent's side of the protocol; axis_agent: it over LCM.
dlc_add_library(dlc_agent_endpoint SOURCES agent_endpoint.cc DEPS dlc_learning dlc_protocol)
dlc_add_program(axis_agent SOURCES main.cc DEPS dlc_agent_endpoint dlc_lcm_bus dlc_process_main)
