# dlc_learning: learning laws, the axis learner, its memory and the agent's durable store. Knows
# no plant: an agent knows only its own axis.
dlc_add_library(dlc_learning LAYER learning
  SOURCES agent_store.cc axis_learner.cc axis_memory.cc input_influence_identification.cc
    learning_law.cc
  DEPS dlc_scenario dlc_storage)
