# dlc_common: the values every layer shares: text and number formatting (and the texts of
# vectors written again unchanged), the scenario error,
# axis labels and output kinds, the protocol mode, a repetition's report and its tracking error,
# the run limits, lateness statistics, the input digest and session ids. Eigen only.
dlc_add_library(dlc_common LAYER common
  SOURCES axis_label.cc formatted_vector_cache.cc lateness_stats.cc output_kind.cc plot_format.cc protocol_mode.cc
          run_limits.cc session.cc text_buffer.cc text_format.cc tracking_error.cc
  DEPS Eigen3::Eigen)
