// dlc_fuzz_seeds OUT_DIR: writes the seed corpus of the endpoint fuzzers, made by the generated
// encoders of today's message types (so that it never goes stale when a .lcm file changes):
// for each run variant of fuzz/fuzz_run.h, the whole protocol (plant, both agents, coordinator,
// wired as the programs wire them) runs on an InMemoryNetwork with a recorder on every channel;
// each endpoint's seeds are what it heard, in order, as a DatagramScript: the whole run, and
// the first message of each of its channels alone.
//   OUT_DIR/plant_endpoint/  OUT_DIR/agent_endpoint/  OUT_DIR/repetition_coordinator/
#include <algorithm>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "axis_agent/agent_endpoint.h"
#include "dlc/learning/axis_learner.h"
#include "coordinator/repetition_coordinator.h"
#include "fuzz/datagram_script.h"
#include "fuzz/fuzz_run.h"
#include "dlc/plants/plant.h"
#include "plant_server/plant_endpoint.h"
#include "dlc/protocol/outboxes.h"
#include "dlc/protocol/wiring.h"
#include "dlc/transport/endpoint_driver.h"
#include "dlc/transport/in_memory_bus.h"

namespace dlc {
namespace fuzz {
namespace {

using Datagram = std::pair<std::string, std::vector<std::uint8_t>>;  // channel, bytes

struct Agent {
  Agent(InMemoryNetwork& network, const Scenario& scenario, int axis)
      : bus(network, "axis_agent" + std::to_string(axis)), outbox(bus, axis), driver(bus),
        endpoint(MakeAxisLearner(scenario, axis), scenario.learning.output, outbox, nullptr,
                 Options(scenario), bus.Now()) {
    WireAgent(driver, axis);
    driver.Attach(&endpoint);
  }
  static AgentEndpoint::Options Options(const Scenario& scenario) {
    AgentEndpoint::Options options;
    options.sample_time = scenario.sample_time;
    options.protocol = scenario.protocol;
    return options;
  }
  InMemoryBus bus;
  BusAgentOutbox outbox;
  EndpointDriver<AgentEndpoint> driver;
  AgentEndpoint endpoint;
};

// Every datagram of one whole run of `scenario`, in the order of delivery (one fixed latency,
// so also the order each endpoint heard them). Throws when the run does not complete.
std::vector<Datagram> RecordRun(const Scenario& scenario) {
  InMemoryNetwork network;  // no loss, 10 us latency
  const int m = scenario.num_axes();
  InMemoryBus recorder(network, "recorder");
  std::vector<Datagram> heard;
  std::vector<std::string> channels = PlantChannels(m);
  for (const std::vector<std::string>& more : {CoordinatorChannels(m), AgentChannels(0)}) {
    channels.insert(channels.end(), more.begin(), more.end());
  }
  for (int i = 1; i < m; ++i) {
    const std::vector<std::string> agent = AgentChannels(i);
    channels.insert(channels.end(), agent.begin() + 1, agent.end());  // DLC_REPETITION once
  }
  for (const std::string& channel : channels) {
    recorder.SubscribeRaw(channel, [&heard, channel](const std::uint8_t* data, std::size_t size) {
      heard.emplace_back(channel, std::vector<std::uint8_t>(data, data + size));
    });
  }

  InMemoryBus plant_bus(network, "plant_server");
  BusPlantOutbox plant_outbox(plant_bus, m);
  EndpointDriver<PlantEndpoint> plant_driver(plant_bus);
  WirePlant(plant_driver, m);
  PlantEndpoint::Options plant_options;
  plant_options.mode = scenario.protocol.mode;
  plant_options.time_scale = scenario.protocol.time_scale;
  PlantEndpoint plant(MakePlant(scenario), plant_outbox, plant_options, network.now());
  plant_driver.Attach(&plant);
  std::vector<std::unique_ptr<Agent>> agents;
  for (int i = 0; i < m; ++i) agents.push_back(std::make_unique<Agent>(network, scenario, i));
  InMemoryBus coordinator_bus(network, "coordinator");
  BusCoordinatorOutbox coordinator_outbox(coordinator_bus);
  EndpointDriver<RepetitionCoordinator> coordinator_driver(coordinator_bus);
  WireCoordinator(coordinator_driver, m);
  RepetitionCoordinator::Run run{kFuzzSession,       m,
                                 scenario.steps(),   scenario.repetitions,
                                 scenario.tolerance, scenario.sample_time,
                                 scenario.protocol.mode, scenario.limits};
  RepetitionCoordinator coordinator(run, coordinator_outbox, RepetitionCoordinator::Options{}, {},
                                    network.now());
  coordinator_driver.Attach(&coordinator);
  network.RunUntil([&] { return coordinator.finished(); }, 1000000);
  if (!coordinator.finished() || !coordinator.failure().empty() ||
      static_cast<int>(coordinator.repetitions().size()) != scenario.repetitions) {
    throw std::runtime_error("the recorded " + ToString(scenario.protocol.mode) +
                             " run did not complete: " + coordinator.failure());
  }
  return heard;
}

void WriteFile(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
  if (!out.flush()) throw std::runtime_error("cannot write " + path.string());
}

// One endpoint's seeds: what it heard of `run` (the datagrams on its `channels`).
void WriteSeeds(const std::filesystem::path& dir, const std::string& prefix, FuzzConfig config,
                const std::vector<std::string>& channels, const std::vector<Datagram>& run) {
  std::filesystem::create_directories(dir);
  DatagramScriptWriter whole(config.byte());
  std::map<int, DatagramScriptWriter> first;
  for (const auto& [channel, bytes] : run) {
    const auto it = std::find(channels.begin(), channels.end(), channel);
    if (it == channels.end()) continue;
    const int index = static_cast<int>(it - channels.begin());
    whole.Add(index, bytes);
    if (first.count(index) == 0) {
      first.emplace(index, DatagramScriptWriter(config.byte())).first->second.Add(index, bytes);
    }
  }
  WriteFile(dir / (prefix + "_run"), whole.bytes());
  for (const auto& [index, script] : first) {
    WriteFile(dir / (prefix + "_" + channels[static_cast<std::size_t>(index)]), script.bytes());
  }
}

int Main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: dlc_fuzz_seeds OUT_DIR (writes the endpoint fuzzers' seed corpus)\n";
    return 2;
  }
  const std::filesystem::path out(argv[1]);
  int files = 0;
  for (int variant = 0; variant < kFuzzVariants; ++variant) {
    const Scenario& scenario = FuzzScenario(variant);
    const std::vector<Datagram> run = RecordRun(scenario);
    const std::string prefix = "v" + std::to_string(variant) + "_" + ToString(scenario.protocol.mode);
    for (const bool session_given : {false, true}) {
      FuzzConfig config;
      config.variant = variant;
      config.session_given = session_given;
      const std::string name = prefix + (session_given ? "_session" : "");
      WriteSeeds(out / "plant_endpoint", name, config, PlantChannels(scenario.num_axes()), run);
      if (!session_given) {  // the coordinator always has its session
        WriteSeeds(out / "repetition_coordinator", name, config,
                   CoordinatorChannels(scenario.num_axes()), run);
      }
      for (int axis = 0; axis < scenario.num_axes(); ++axis) {
        config.axis = axis;
        WriteSeeds(out / "agent_endpoint", name + "_axis" + std::to_string(axis), config,
                   AgentChannels(axis), run);
      }
    }
    files += static_cast<int>(run.size());
  }
  std::cout << "dlc_fuzz_seeds: seeds from " << files << " recorded datagrams in " << out.string()
            << '\n';
  return 0;
}

}  // namespace
}  // namespace fuzz
}  // namespace dlc

int main(int argc, char** argv) {
  try {
    return dlc::fuzz::Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "dlc_fuzz_seeds: " << e.what() << '\n';
    return 1;
  }
}
