# dlc_bus: the Bus interface, the in-memory network in virtual time and the fault-injecting
# wrapper; no LCM. dlc_netns: private network namespaces. dlc_lcm_bus: LCM on a Boost.Asio loop,
# the process bus, the options every process shares (the exit codes: dlc_command_line), the LCM
# ping-pong yardstick: the only library that links LCM.
dlc_add_library(dlc_bus SOURCES bus.cc fault_plan.cc faulty_bus.cc in_memory_bus.cc)
dlc_add_library(dlc_netns SOURCES private_netns.cc)
dlc_add_library(dlc_lcm_bus
  SOURCES lcm_bus.cc ping_pong.cc process_bus.cc process_main.cc
  DEPS dlc_bus dlc_command_line dlc_lcmtypes PkgConfig::LCM Boost::headers Threads::Threads)
if(TARGET CLI11::CLI11)
  target_link_libraries(dlc_lcm_bus PUBLIC CLI11::CLI11)
endif()
