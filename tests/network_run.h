#pragma once

// The whole protocol in one test process: plant, agent and coordinator endpoints, each on its
// own InMemoryBus and wired as the processes wire them (protocol/wiring.h), over an
// InMemoryNetwork that loses, duplicates, delays and reorders messages from a seed, with agents
// killed (their bus destroyed) and restarted from their AgentStore. Shared by the protocol
// tests of every mode.

#include <chrono>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "axis_agent/agent_endpoint.h"
#include "axis_agent/agent_store.h"
#include "cli/study.h"
#include "coordinator/repetition_coordinator.h"
#include "coordinator/run_record.h"
#include "plant_server/plant_endpoint.h"
#include "plant_server/plant_registry.h"
#include "protocol/outboxes.h"
#include "protocol/wiring.h"
#include "tests/test_support.h"
#include "transport/endpoint_driver.h"
#include "transport/in_memory_bus.h"

namespace dlc {
namespace test {

/// The session of every run over the network.
inline constexpr int64_t kNetworkSession = 4242424242LL;


inline AgentEndpoint::Options AgentOptions(const Scenario& scenario) {
  AgentEndpoint::Options options;
  options.sample_time = scenario.sample_time;
  options.protocol = scenario.protocol;
  return options;
}

/// One axis_agent process on the in-memory network: its bus, outbox, driver and endpoint, wired
/// as axis_agent's main wires them. Destroying it is a SIGKILL: what it did not save is lost.
struct AgentProcess {
  AgentProcess(InMemoryNetwork& net, const Scenario& scenario, int axis, const AgentStore* store)
      : bus(net, "axis_agent" + std::to_string(axis)),
        outbox(bus, axis),
        driver(bus),
        endpoint(MakeAxisLearner(scenario, axis), scenario.learning.output, outbox, store,
                 AgentOptions(scenario), bus.Now()) {
    WireAgent(driver, axis);
    driver.Attach(&endpoint);
  }
  InMemoryBus bus;
  BusAgentOutbox outbox;
  EndpointDriver<AgentEndpoint> driver;
  AgentEndpoint endpoint;
};

/// One-way latency of every message, uniform in [min, max].
struct Latency {
  std::chrono::microseconds min{10}, max{3000};
};

/// What the plant said at the end of a run over the network.
struct PlantCounts {
  int64_t misses = 0;
  int64_t retransmissions = 0;
  uint64_t steps_timed = 0;
};

/// Runs the endpoints, each on its own InMemoryBus, over an InMemoryNetwork that loses,
/// duplicates and reorders (latency 10 µs to 3 ms unless `latency` says otherwise) from `seed`,
/// in the scenario's protocol.mode. With kill_probability > 0, after each delivery agent
/// `victim` is, with that probability, destroyed (SIGKILL) and 30 ms later replaced by a new
/// process resuming from the same AgentStore folder; returns how often in `kills`.
inline RunRecord RunOverNetwork(const Scenario& scenario, double drop, double duplicate, unsigned seed,
                         double kill_probability = 0.0, int* kills = nullptr,
                         Latency latency = {}, PlantCounts* plant_counts = nullptr) {
  InMemoryNetwork::Options link;
  link.drop = drop;
  link.duplicate = duplicate;
  link.min_latency = latency.min;
  link.max_latency = latency.max;
  link.seed = seed;
  InMemoryNetwork net(link);
  std::mt19937 killer(seed + 1000);
  const int m = scenario.num_axes();
  const int victim = m - 1;
  const FreshDir dir("lockstep_protocol_" + std::to_string(seed));
  std::vector<std::unique_ptr<AgentStore>> stores;
  for (int i = 0; i < m; ++i) stores.push_back(std::make_unique<AgentStore>(dir.string(), i));

  InMemoryBus plant_bus(net, "plant_server");
  BusPlantOutbox plant_outbox(plant_bus, m);
  EndpointDriver<PlantEndpoint> plant_driver(plant_bus);
  WirePlant(plant_driver, m);
  PlantEndpoint::Options plant_options;
  plant_options.mode = scenario.protocol.mode;
  plant_options.time_scale = scenario.protocol.time_scale;
  PlantEndpoint plant(MakePlant(scenario), plant_outbox, plant_options, net.now());
  plant_driver.Attach(&plant);

  std::vector<std::unique_ptr<AgentProcess>> agents;
  for (int i = 0; i < m; ++i) {
    agents.push_back(std::make_unique<AgentProcess>(net, scenario, i, stores[i].get()));
  }

  InMemoryBus coordinator_bus(net, "coordinator");
  BusCoordinatorOutbox coordinator_outbox(coordinator_bus);
  EndpointDriver<RepetitionCoordinator> coordinator_driver(coordinator_bus);
  WireCoordinator(coordinator_driver, m);
  RepetitionCoordinator::Run run{kNetworkSession, m, scenario.steps(), scenario.repetitions,
                                 scenario.tolerance, scenario.sample_time,
                                 scenario.protocol.mode, scenario.limits};
  RepetitionCoordinator coordinator(run, coordinator_outbox, RepetitionCoordinator::Options{}, {},
                                    net.now());
  coordinator_driver.Attach(&coordinator);

  if (kill_probability > 0) {
    net.SetAfterEachDelivery([&] {
      if (!agents[victim] || std::uniform_real_distribution<double>(0, 1)(killer) >= kill_probability) {
        return;
      }
      agents[victim].reset();  // killed now; up again 30 ms later with only what it saved
      if (kills != nullptr) ++*kills;
      net.ScheduleAt(net.now() + std::chrono::milliseconds(30), [&] {
        agents[victim] = std::make_unique<AgentProcess>(net, scenario, victim, stores[victim].get());
      });
    });
  }
  net.RunUntil([&] { return coordinator.finished() || !plant.failure().empty(); }, 10000000);
  EXPECT_TRUE(plant.failure().empty()) << plant.failure();
  EXPECT_TRUE(coordinator.finished());
  EXPECT_TRUE(coordinator.failure().empty()) << coordinator.failure();
  if (drop > 0) {
    EXPECT_GT(plant.retransmissions(), 0);
    EXPECT_GT(net.dropped(), 0);
  }
  if (duplicate > 0) {
    EXPECT_GT(plant.ignored().duplicate + plant.ignored().stale, 0);
  }
  if (plant_counts != nullptr) {
    *plant_counts = {plant.misses(), plant.retransmissions(), plant.timing().count()};
  }
  RunRecord record;
  record.sample_time = scenario.sample_time;
  record.num_axes = m;
  record.repetitions = coordinator.repetitions();
  return record;
}

inline void ExpectSameRecord(const RunRecord& got, const RunRecord& want) {
  ASSERT_EQ(got.repetitions.size(), want.repetitions.size());
  for (size_t j = 0; j < want.repetitions.size(); ++j) {
    for (size_t i = 0; i < want.repetitions[j].size(); ++i) {
      const AxisRepetitionReport& a = got.repetitions[j][i];
      const AxisRepetitionReport& b = want.repetitions[j][i];
      EXPECT_EQ(a.rep, b.rep);
      EXPECT_EQ(a.max_abs_error, b.max_abs_error) << "rep " << j + 1 << " axis " << i;
      EXPECT_EQ(a.rms_error, b.rms_error);
      EXPECT_EQ(a.output, b.output);
      EXPECT_EQ(a.input, b.input);
    }
  }
}

/// Example 1 with a = 5, `repetitions` repetitions and the input influences resolved, after
/// `overrides` (e.g. protocol.mode=batch).
inline Scenario Example1Study(int repetitions, std::vector<std::string> overrides = {}) {
  overrides.insert(overrides.begin(), {"plant.coupling=5",
                                       "repetitions=" + std::to_string(repetitions),
                                       "plots.repetitions=[1]"});
  Scenario s = LoadScenario(DLC_SOURCE_DIR "/scenarios/example1.yaml", overrides);
  ResolveInputInfluences(s, *MakePlant(s));
  return s;
}

}  // namespace test
}  // namespace dlc
