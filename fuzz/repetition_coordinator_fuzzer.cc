// libFuzzer harness: RepetitionCoordinator as coordinator runs it, fed a script of raw datagrams
// on the channels it hears (PLANT_STATUS, AXIS<i>_REPORT): fuzz/datagram_script.h.
#include <chrono>
#include <cstddef>
#include <cstdint>

#include "coordinator/repetition_coordinator.h"
#include "fuzz/fuzz_run.h"
#include "fuzz/rogue_sender.h"
#include "dlc/protocol/outboxes.h"
#include "dlc/protocol/wiring.h"
#include "dlc/transport/endpoint_driver.h"
#include "dlc/transport/in_memory_bus.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dlc;
  const fuzz::FuzzConfig config = fuzz::FuzzConfig::Of(size > 0 ? data[0] : 0);
  const Scenario& scenario = fuzz::FuzzScenario(config.variant);
  const int num_axes = scenario.num_axes();

  InMemoryNetwork network;
  InMemoryBus bus(network, "coordinator");
  BusCoordinatorOutbox outbox(bus);
  RepetitionCoordinator::Options options;
  options.peer_timeout = std::chrono::milliseconds(200);  // reachable within a script
  RepetitionCoordinator::Run run{fuzz::kFuzzSession,  num_axes,
                                 scenario.steps(),    scenario.repetitions,
                                 scenario.tolerance,  scenario.sample_time,
                                 scenario.protocol.mode, scenario.limits};
  EndpointDriver<RepetitionCoordinator> driver(bus);
  WireCoordinator(driver, num_axes);
  RepetitionCoordinator coordinator(run, outbox, options, {}, bus.Now());
  driver.Attach(&coordinator);

  fuzz::RogueSender rogue(network, bus, fuzz::CoordinatorChannels(num_axes));
  rogue.Play(data, size, [&] { return coordinator.finished(); });
  (void)coordinator.Summary();
  return 0;
}
