# dlc_core: trajectories, scenarios (YAML view, schema, --set overrides, validation), the plant
# type and learning rule registries, lifted analysis, shared value types and a clocked loop's
# lateness statistics.
# Knows Eigen and yaml-cpp; nothing of plants' internals, learning memory or LCM.
dlc_add_library(dlc_core
  SOURCES axis_label.cc coupled_lti_type.cc largest_eigenvalue.cc lateness_stats.cc learning_rules.cc
          eigenvalue_tracks.cc learning_forecast.cc lifted_analysis.cc lifted_operator.cc matrix_free_lifted.cc
          output_kind.cc plant_types.cc plot_format.cc polar_robot_type.cc protocol_mode.cc run_limits.cc scenario.cc scenario_overrides.cc
          scenario_schema.cc text_buffer.cc text_format.cc durable_file.cc process_config.cc
          scenario_readers.cc slotted_file.cc folder_lock.cc tracking_error.cc trajectory.cc
          trajectory_note.cc yaml_view.cc
  DEPS Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json)
