#pragma once

// The whole protocol in one test process: plant, agent and coordinator endpoints, each on its
// own InMemoryBus and wired as the processes wire them (protocol/wiring.h), over an
// InMemoryNetwork that loses, duplicates, delays and reorders messages from a seed, with an
// agent, the plant or the coordinator killed (its bus destroyed) and restarted (an agent from
// its AgentStore, the coordinator from its RunJournal). Shared by the protocol
// tests of every mode.

#include <chrono>
#include <initializer_list>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "axis_agent/agent_endpoint.h"
#include "axis_agent/agent_store.h"
#include "cli/study.h"
#include "coordinator/repetition_coordinator.h"
#include "coordinator/run_journal.h"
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

/// The plant_server process on the in-memory network, wired as plant_server's main wires it.
/// Destroying it is a SIGKILL: it keeps nothing, and a new one starts as the restarted process
/// does, from IDLE.
struct PlantProcess {
  PlantProcess(InMemoryNetwork& net, const Scenario& scenario)
      : bus(net, "plant_server"),
        outbox(bus, scenario.num_axes()),
        driver(bus),
        endpoint(MakePlant(scenario), outbox, Options(scenario), bus.Now()) {
    WirePlant(driver, scenario.num_axes());
    driver.Attach(&endpoint);
  }
  static PlantEndpoint::Options Options(const Scenario& scenario) {
    PlantEndpoint::Options options;
    options.mode = scenario.protocol.mode;
    options.time_scale = scenario.protocol.time_scale;
    return options;
  }
  InMemoryBus bus;
  BusPlantOutbox outbox;
  EndpointDriver<PlantEndpoint> driver;
  PlantEndpoint endpoint;
};

/// The coordinator process on the in-memory network, wired as coordinator's main wires it and,
/// like it, recording each repetition in its RunJournal at `journal_path` before the next one
/// starts. Destroying it is a SIGKILL; a new one resumes from the journal.
struct CoordinatorProcess {
  CoordinatorProcess(InMemoryNetwork& net, const Scenario& scenario,
                     const std::string& journal_path)
      : bus(net, "coordinator"),
        outbox(bus),
        driver(bus),
        journal(journal_path, RunOf(scenario)),
        endpoint(journal.run(), outbox, RepetitionCoordinator::Options{},
                 [this](const std::vector<AxisRepetitionReport>& reports) {
                   journal.Append(reports);
                 },
                 bus.Now(), journal.TakeRecorded()) {
    WireCoordinator(driver, scenario.num_axes());
    driver.Attach(&endpoint);
  }
  static RepetitionCoordinator::Run RunOf(const Scenario& scenario) {
    return RepetitionCoordinator::Run{kNetworkSession,     scenario.num_axes(),
                                      scenario.steps(),    scenario.repetitions,
                                      scenario.tolerance,  scenario.sample_time,
                                      scenario.protocol.mode, scenario.limits};
  }
  InMemoryBus bus;
  BusCoordinatorOutbox outbox;
  EndpointDriver<RepetitionCoordinator> driver;
  RunJournal journal;
  RepetitionCoordinator endpoint;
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

/// The process RunOverNetwork kills.
enum class Victim { kLastAgent, kPlant, kCoordinator };

/// Runs the endpoints, each on its own InMemoryBus, over an InMemoryNetwork that loses,
/// duplicates and reorders (latency 10 µs to 3 ms unless `latency` says otherwise) from `seed`,
/// in the scenario's protocol.mode. With kill_probability > 0, after each delivery `victim` (the
/// last agent, the plant or the coordinator) is, with that probability, destroyed (SIGKILL) and
/// 30 ms later replaced by a new process with the same arguments: an agent resumes from the
/// same AgentStore folder, the coordinator from its RunJournal, the plant from nothing; returns
/// how often in `kills`. The plant's counts are the last plant process's.
inline RunRecord RunOverNetwork(const Scenario& scenario, double drop, double duplicate, unsigned seed,
                         double kill_probability = 0.0, int* kills = nullptr,
                         Latency latency = {}, PlantCounts* plant_counts = nullptr,
                         Victim victim = Victim::kLastAgent) {
  InMemoryNetwork::Options link;
  link.drop = drop;
  link.duplicate = duplicate;
  link.min_latency = latency.min;
  link.max_latency = latency.max;
  link.seed = seed;
  InMemoryNetwork net(link);
  std::mt19937 killer(seed + 1000);
  const int m = scenario.num_axes();
  const int victim_axis = m - 1;
  const FreshDir dir("lockstep_protocol_" + std::to_string(seed));
  const std::string journal_path = (dir / RunJournal::kFileName).string();
  std::vector<std::unique_ptr<AgentStore>> stores;
  for (int i = 0; i < m; ++i) stores.push_back(std::make_unique<AgentStore>(dir.string(), i));

  auto plant = std::make_unique<PlantProcess>(net, scenario);
  std::vector<std::unique_ptr<AgentProcess>> agents;
  for (int i = 0; i < m; ++i) {
    agents.push_back(std::make_unique<AgentProcess>(net, scenario, i, stores[i].get()));
  }
  auto coordinator = std::make_unique<CoordinatorProcess>(net, scenario, journal_path);

  if (kill_probability > 0) {
    net.SetAfterEachDelivery([&] {
      const bool up = victim == Victim::kLastAgent ? agents[victim_axis] != nullptr
                      : victim == Victim::kPlant   ? plant != nullptr
                                                   : coordinator != nullptr;
      if (!up || std::uniform_real_distribution<double>(0, 1)(killer) >= kill_probability) {
        return;
      }
      // Killed now; up again 30 ms later with only what it saved.
      switch (victim) {
        case Victim::kLastAgent: agents[victim_axis].reset(); break;
        case Victim::kPlant: plant.reset(); break;
        case Victim::kCoordinator: coordinator.reset(); break;
      }
      if (kills != nullptr) ++*kills;
      net.ScheduleAt(net.now() + std::chrono::milliseconds(30), [&] {
        switch (victim) {
          case Victim::kLastAgent:
            agents[victim_axis] =
                std::make_unique<AgentProcess>(net, scenario, victim_axis, stores[victim_axis].get());
            break;
          case Victim::kPlant: plant = std::make_unique<PlantProcess>(net, scenario); break;
          case Victim::kCoordinator:
            coordinator = std::make_unique<CoordinatorProcess>(net, scenario, journal_path);
            break;
        }
      });
    });
  }
  const auto plant_failed = [&] { return plant && !plant->endpoint.failure().empty(); };
  net.RunUntil([&] { return (coordinator && coordinator->endpoint.finished()) || plant_failed(); },
               10000000);
  net.SetAfterEachDelivery({});
  if (plant) {
    EXPECT_TRUE(plant->endpoint.failure().empty()) << plant->endpoint.failure();
  }
  EXPECT_TRUE(coordinator && coordinator->endpoint.finished());
  if (!coordinator) return RunRecord{};
  EXPECT_TRUE(coordinator->endpoint.failure().empty()) << coordinator->endpoint.failure();
  if (plant && drop > 0 && victim != Victim::kPlant) {
    EXPECT_GT(plant->endpoint.retransmissions(), 0);
    EXPECT_GT(net.dropped(), 0);
  }
  if (plant && duplicate > 0 && victim != Victim::kPlant) {
    EXPECT_GT(plant->endpoint.ignored().duplicate + plant->endpoint.ignored().stale, 0);
  }
  if (plant_counts != nullptr && plant) {
    *plant_counts = {plant->endpoint.misses(), plant->endpoint.retransmissions(),
                     plant->endpoint.timing().count()};
  }
  RunRecord record;
  record.sample_time = scenario.sample_time;
  record.num_axes = m;
  record.repetitions = coordinator->endpoint.repetitions();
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

/// Runs `scenario` once per seed over a network that drops and duplicates 5 % of datagrams,
/// killing and restarting `victim` after each delivery with probability `kill_probability`, and
/// expects every run's record to equal the in-process study's, bit for bit. Returns the kills of
/// all the runs, for the caller to check there were enough to mean anything.
inline int ExpectSameRecordUnderKills(const Scenario& scenario,
                                      std::initializer_list<unsigned> seeds,
                                      double kill_probability, Victim victim) {
  const RunRecord truth = RunInProcessStudy(scenario);
  int kills = 0;
  for (unsigned seed : seeds) {
    SCOPED_TRACE(seed);
    ExpectSameRecord(
        RunOverNetwork(scenario, 0.05, 0.05, seed, kill_probability, &kills, {}, nullptr, victim),
        truth);
  }
  return kills;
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
