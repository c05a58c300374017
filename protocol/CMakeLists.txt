# dlc_protocol: the lock-step protocol's vocabulary: channel names (the one spelling), the
# session watch, the census of coordinators and the counters, the report's wire form, the
# outboxes and the wiring tables.
# Uses the generated lcmtypes (headers only) and the Bus interface; links no LCM library.
dlc_add_library(dlc_protocol
  SOURCES channels.cc coordinator_census.cc coordinator_watch.cc key_set.cc report_message.cc
          role.cc session.cc
  DEPS dlc_core dlc_bus dlc_auth dlc_lcmtypes)
