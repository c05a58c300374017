# dlc_scenario: trajectories and scenarios (YAML view, schema, --set overrides, validation), the
# learning rules and the plant types a scenario may name (plant_types/: each type's keys and what
# it offers the axes; its dynamics are in dlc/plants), and the per-process files of dlc split.
dlc_add_library(dlc_scenario LAYER scenario
  SOURCES learning_rules.cc plant_imperfections.cc plant_types.cc plant_types/coupled_lti_type.cc
          plant_types/mjcf_dependencies.cc plant_types/mujoco_type.cc
          plant_types/polar_robot_type.cc process_config.cc q_filter_spec.cc scenario.cc
          scenario_overrides.cc
          scenario_readers.cc scenario_schema.cc trajectory.cc trajectory_note.cc yaml_view.cc
  DEPS dlc_common dlc_storage dlc_analysis yaml-cpp)
