# dlc_run_record: results of a run (CSV, plots via dlc_plot, progress lines), no LCM. dlc_coordinator: the
# repetition state machine, an endpoint knowing nothing of dynamics or learning, and its journal
# (the durable state a restarted coordinator resumes from).
dlc_add_library(dlc_run_record SOURCES run_folder.cc run_record.cc run_record_reader.cc DEPS dlc_core dlc_plot)
dlc_add_library(dlc_coordinator SOURCES repetition_coordinator.cc run_journal.cc DEPS dlc_protocol)
dlc_add_program(coordinator SOURCES main.cc DEPS dlc_coordinator dlc_run_record dlc_lcm_bus dlc_process_main)
