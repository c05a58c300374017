// libFuzzer harness: PlantEndpoint as plant_server runs it, fed a script of raw datagrams on the
// channels it hears (DLC_REPETITION, AXIS<i>_INPUT, AXIS<i>_TABLE): fuzz/datagram_script.h.
#include <chrono>
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_run.h"
#include "fuzz/rogue_sender.h"
#include "dlc/plants/plant.h"
#include "plant_server/plant_endpoint.h"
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
  InMemoryBus bus(network, "plant_server");
  BusPlantOutbox outbox(bus, num_axes);
  PlantEndpoint::Options options;
  options.peer_timeout = std::chrono::milliseconds(200);  // reachable within a script
  options.session = config.session_given ? fuzz::kFuzzSession : 0;
  options.mode = scenario.protocol.mode;
  options.time_scale = scenario.protocol.time_scale;
  EndpointDriver<PlantEndpoint> driver(bus);
  WirePlant(driver, num_axes);
  PlantEndpoint endpoint(MakePlant(scenario), outbox, options, bus.Now());
  driver.Attach(&endpoint);

  fuzz::RogueSender rogue(network, bus, fuzz::PlantChannels(num_axes));
  rogue.Play(data, size, [&] { return endpoint.finished(); });
  (void)endpoint.Summary();
  return 0;
}
