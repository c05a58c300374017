# dlc_records: what a run leaves: its results (CSV, plots, progress lines) and their reader, the
# run it was (run_spec.h), the coordinator's journal, and the run folder (claimed, cleared, kept).
dlc_add_library(dlc_records LAYER records
  SOURCES history_rows.cc run_comparison.cc run_folder.cc run_journal.cc run_record.cc run_record_reader.cc
  DEPS dlc_common dlc_storage dlc_plot)
