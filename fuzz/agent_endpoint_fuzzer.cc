// libFuzzer harness: AgentEndpoint as axis_agent runs it (no --memory), fed a script of raw
// datagrams on the channels it hears (DLC_REPETITION, AXIS<i>_OUTPUT, AXIS<i>_HISTORY):
// fuzz/datagram_script.h.
#include <chrono>
#include <cstddef>
#include <cstdint>

#include "axis_agent/agent_endpoint.h"
#include "dlc/learning/axis_learner.h"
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
  const int axis = config.axis;

  InMemoryNetwork network;
  InMemoryBus bus(network, "axis_agent");
  BusAgentOutbox outbox(bus, axis);
  AgentEndpoint::Options options;
  options.peer_timeout = std::chrono::milliseconds(200);  // reachable within a script
  options.session = config.session_given ? fuzz::kFuzzSession : 0;
  options.sample_time = scenario.sample_time;
  options.protocol = scenario.protocol;
  EndpointDriver<AgentEndpoint> driver(bus);
  WireAgent(driver, axis);
  AgentEndpoint endpoint(MakeAxisLearner(scenario, axis), scenario.learning.output, outbox,
                         nullptr, options, bus.Now());
  driver.Attach(&endpoint);

  fuzz::RogueSender rogue(network, bus, fuzz::AgentChannels(axis));
  rogue.Play(data, size, [&] { return endpoint.finished(); });
  (void)endpoint.Summary();
  return 0;
}
