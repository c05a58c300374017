# dlc_plants: the Plant interface (plant.h: Step -> DoStep, Measure -> DoMeasure, with the noise,
# loads and saturation of every type; plant_noise.h their random numbers), the registry of plant factories,
# and one folder per plant type with its dynamics: coupled_lti/, polar_robot/, mujoco/ (the only
# code that links MuJoCo).
dlc_add_library(dlc_plants LAYER plants
  SOURCES plant.cc plant_noise.cc plant_registry.cc ltv_discretization.cc coupled_lti/coupled_lti_plant.cc
          mujoco/mujoco_error_handler.cc mujoco/mujoco_plant.cc
          polar_robot/polar_robot_dynamics.cc polar_robot/polar_robot_plant.cc
  DEPS dlc_scenario dlc_analysis MuJoCo::mujoco)
