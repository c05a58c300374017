# dlc_protocol: the protocol's vocabulary: channel names (the one spelling), the session watch
# and the admission checks (session, repetition, p, T and mode),
# the census of coordinators and the counters, the report's wire form, refusals, the key set,
# the outboxes and the wiring tables. Uses the generated lcmtypes (headers only) and the Bus
# interface; links no LCM library.
dlc_add_library(dlc_protocol LAYER protocol
  SOURCES admission.cc channels.cc coordinator_census.cc coordinator_watch.cc key_set.cc refusal.cc
          report_message.cc role.cc
  DEPS dlc_common dlc_storage dlc_bus dlc_auth dlc_lcmtypes)
