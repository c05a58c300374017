# dlc_analysis: the lifted system of a sampled linear model: dense and matrix-free operators,
# the Lanczos largest singular value, the learning forecast, eigenvalue tracks, digital filters
# (Butterworth, zero-phase filtfilt: the Q-filters). Eigen only.
dlc_add_library(dlc_analysis LAYER analysis
  SOURCES digital_filter.cc eigenvalue_tracks.cc largest_eigenvalue.cc learning_forecast.cc
          lifted_analysis.cc lifted_operator.cc matrix_free_lifted.cc q_filtered_lifted.cc
          zero_phase_filter.cc
  DEPS dlc_common)
