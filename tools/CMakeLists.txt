# Helper programs for tests on a real or emulated network (not part of a dlc run).
# nfqueue_delay: latency for packets that iptables queues (libnetfilter-queue-dev; optional:
# without it the test that needs it reports SKIP).
pkg_check_modules(NETFILTER_QUEUE QUIET IMPORTED_TARGET libnetfilter_queue)
if(NETFILTER_QUEUE_FOUND)
  add_executable(nfqueue_delay nfqueue_delay.cc)
  target_link_libraries(nfqueue_delay PRIVATE PkgConfig::NETFILTER_QUEUE dlc_command_line)
  if(TARGET CLI11::CLI11)
    target_link_libraries(nfqueue_delay PRIVATE CLI11::CLI11)
  endif()
else()
  message(STATUS "libnetfilter_queue not found: tools/nfqueue_delay not built "
                 "(apt-get install libnetfilter-queue-dev)")
endif()
