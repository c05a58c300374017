#pragma once

// The whole protocol in one test process: plant, agent and coordinator endpoints, each on its
// own InMemoryBus and wired as the processes wire them (dlc/protocol/wiring.h), over an
// InMemoryNetwork that loses, duplicates, delays and reorders messages from a seed, with an
// agent, the plant or the coordinator killed (its bus destroyed) and restarted (an agent from
// its AgentStore, the coordinator from its RunJournal). Shared by the protocol
// tests of every mode.

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "axis_agent/agent_endpoint.h"
#include "dlc/learning/agent_store.h"
#include "dlc/study/study.h"
#include "coordinator/repetition_coordinator.h"
#include "dlc/records/run_journal.h"
#include "dlc/records/run_record.h"
#include "dlc/storage/durable_file.h"
#include "plant_server/plant_endpoint.h"
#include "dlc/plants/plant_registry.h"
#include "dlc/protocol/outboxes.h"
#include "dlc/protocol/wiring.h"
#include "tests/support/test_support.h"
#include "dlc/transport/endpoint_driver.h"
#include "dlc/transport/in_memory_bus.h"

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

/// The coordinator process on the in-memory network, wired as coordinator's main wires it,
/// recording each repetition in its RunJournal at `journal_path` once the next one is started
/// (at once, where coordinator's main records on a thread awaited before END and the START
/// after). Destroying it is a SIGKILL; a new one resumes from the journal.
struct CoordinatorProcess {
  /// While `*journal_disk_full` (when given) holds, appending to the journal throws
  /// DurableFileError as RunJournal::Append does on a full disk, and nothing is appended; the
  /// exception leaves the network's Run (the process dies of it, as coordinator's main does).
  CoordinatorProcess(InMemoryNetwork& net, const Scenario& scenario,
                     const std::string& journal_path, const bool* journal_disk_full = nullptr)
      : bus(net, "coordinator"),
        outbox(bus),
        driver(bus),
        journal(journal_path, RunOf(scenario)),
        endpoint(journal.run(), outbox, RepetitionCoordinator::Options{},
                 [this, journal_disk_full](const std::vector<AxisRepetitionReport>& reports) {
                   if (journal_disk_full != nullptr && *journal_disk_full) {
                     throw DurableFileError(journal.path(), "write failed: No space left on device");
                   }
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

/// The process RunOverNetwork kills; kEverything: all of them at once.
enum class Victim { kLastAgent, kPlant, kCoordinator, kEverything };

/// The processes of one run over an InMemoryNetwork, started as a run's are (the plant, the
/// agents, then the coordinator), each of which can be killed (destroyed: a SIGKILL, only what
/// it saved remains) and started again with the same arguments: an agent from its --memory
/// folder (`dir`, read afresh by a new AgentStore), the coordinator from its journal in `dir`,
/// the plant from nothing. A full disk can be simulated for the journal (journal_disk_full) and
/// for each agent's memory (memory_disk_full[axis]: every sync fails with ENOSPC and the slot
/// being written is left torn, as a write that ran out of space leaves it).
/// Precondition: `net`, `scenario` and `dir` outlive it.
class NetworkProcesses {
 public:
  NetworkProcesses(InMemoryNetwork& net, const Scenario& scenario, const std::string& dir)
      : memory_disk_full(scenario.num_axes(), false),
        agents(scenario.num_axes()),
        net_(net),
        scenario_(scenario),
        dir_(dir),
        journal_path_((std::filesystem::path(dir) / RunJournal::kFileName).string()),
        stores_(scenario.num_axes()) {
    Start(Victim::kEverything);
  }
  ~NetworkProcesses() { Kill(Victim::kEverything); }  // the agents before their stores
  NetworkProcesses(const NetworkProcesses&) = delete;
  NetworkProcesses& operator=(const NetworkProcesses&) = delete;

  bool IsUp(Victim victim) const {
    switch (victim) {
      case Victim::kLastAgent: return agents.back() != nullptr;
      case Victim::kPlant: return plant != nullptr;
      case Victim::kCoordinator: return coordinator != nullptr;
      case Victim::kEverything: break;
    }
    return plant && coordinator &&
           std::all_of(agents.begin(), agents.end(), [](const auto& a) { return a != nullptr; });
  }
  void Kill(Victim victim) {
    if (victim == Victim::kCoordinator || victim == Victim::kEverything) coordinator.reset();
    if (victim == Victim::kLastAgent) agents.back().reset();
    if (victim == Victim::kEverything) {
      for (auto& agent : agents) agent.reset();
    }
    if (victim == Victim::kPlant || victim == Victim::kEverything) plant.reset();
  }
  /// Starts the victim's processes anew, as a run starts them. Precondition: they are down.
  void Start(Victim victim) {
    if (victim == Victim::kPlant || victim == Victim::kEverything) {
      plant = std::make_unique<PlantProcess>(net_, scenario_);
    }
    if (victim == Victim::kLastAgent) StartAgent(scenario_.num_axes() - 1);
    if (victim == Victim::kEverything) {
      for (int i = 0; i < scenario_.num_axes(); ++i) StartAgent(i);
    }
    if (victim == Victim::kCoordinator || victim == Victim::kEverything) {
      coordinator =
          std::make_unique<CoordinatorProcess>(net_, scenario_, journal_path_, &journal_disk_full);
    }
  }
  /// The coordinator has ended (or failed), or the plant has failed: the run is over.
  bool Ended() const {
    return (coordinator && coordinator->endpoint.finished()) ||
           (plant && !plant->endpoint.failure().empty());
  }

  bool journal_disk_full = false;
  std::vector<bool> memory_disk_full;  ///< by axis
  std::unique_ptr<PlantProcess> plant;
  std::vector<std::unique_ptr<AgentProcess>> agents;
  std::unique_ptr<CoordinatorProcess> coordinator;

 private:
  void StartAgent(int axis) {
    stores_[axis].reset();  // one store per folder and axis at a time
    stores_[axis] = std::make_unique<AgentStore>(dir_, axis, MemorySyncs(axis));
    agents[axis] = std::make_unique<AgentProcess>(net_, scenario_, axis, stores_[axis].get());
  }
  // Success, or ENOSPC while memory_disk_full[axis]; a slot overwritten in place (fdatasync)
  // then holds nothing: a write that ran out of space leaves it torn.
  SyncCalls MemorySyncs(int axis) {
    // A SIGKILL (unlike a power cut) keeps what was written: no sync needed for a restart.
    const auto call = [this, axis](bool tears) {
      return [this, axis, tears](int fd) {
        if (!memory_disk_full[axis]) return 0;
        if (tears && ::ftruncate(fd, 0) != 0) return -1;
        errno = ENOSPC;
        return -1;
      };
    };
    return SyncCalls{call(false), call(true), call(false)};
  }

  InMemoryNetwork& net_;
  const Scenario& scenario_;
  std::string dir_;
  std::string journal_path_;
  std::vector<std::unique_ptr<AgentStore>> stores_;
};

/// What `coordinator` recorded of the run of `scenario`.
inline RunRecord RecordOf(const Scenario& scenario, const RepetitionCoordinator& coordinator) {
  RunRecord record;
  record.sample_time = scenario.sample_time;
  record.num_axes = scenario.num_axes();
  record.repetitions = coordinator.repetitions();
  return record;
}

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
  const FreshDir dir("lockstep_protocol_" + std::to_string(seed));
  NetworkProcesses run(net, scenario, dir.string());

  if (kill_probability > 0) {
    net.SetAfterEachDelivery([&] {
      if (!run.IsUp(victim) ||
          std::uniform_real_distribution<double>(0, 1)(killer) >= kill_probability) {
        return;
      }
      // Killed now; up again 30 ms later with only what it saved.
      run.Kill(victim);
      if (kills != nullptr) ++*kills;
      net.ScheduleAt(net.now() + std::chrono::milliseconds(30), [&] { run.Start(victim); });
    });
  }
  net.RunUntil([&] { return run.Ended(); }, 10000000);
  net.SetAfterEachDelivery({});
  const std::unique_ptr<PlantProcess>& plant = run.plant;
  const std::unique_ptr<CoordinatorProcess>& coordinator = run.coordinator;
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
  return RecordOf(scenario, coordinator->endpoint);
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
