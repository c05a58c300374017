# dlc_bus: the Bus interface, the in-memory network in virtual time, the fault-injecting
# wrapper and the timer queue LcmBus keeps; no LCM. dlc_auth: message tags and the
# authenticating bus (libsodium); no LCM. dlc_netns: private network namespaces. dlc_lcm_bus:
# LCM on a Boost.Asio loop, the process bus, the LCM ping-pong yardstick, an LCM log played back
# as a bus (dlc replay): the only library that links LCM.
dlc_add_library(dlc_bus LAYER transport
  SOURCES bus.cc fault_plan.cc faulty_bus.cc in_memory_bus.cc timer_queue.cc)
dlc_add_library(dlc_auth LAYER transport SOURCES message_auth.cc authenticating_bus.cc
  DEPS dlc_bus PkgConfig::SODIUM)
dlc_add_library(dlc_netns LAYER transport SOURCES private_netns.cc)
dlc_add_library(dlc_lcm_bus LAYER transport
  SOURCES lcm_bus.cc lcm_log_bus.cc ping_pong.cc process_bus.cc
  DEPS dlc_bus dlc_auth dlc_lcmtypes PkgConfig::LCM Boost::headers Threads::Threads)
