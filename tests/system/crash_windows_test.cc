// Every crash window of one repetition, in virtual time, in lock-step, realtime and batch: the
// whole run (plant, agents, coordinator) killed at once after each message delivery of
// repetition kRep, or a process dying of a full disk at each of its durable writes of kRep,
// then everything started again with the same arguments (the agents from their --memory
// folders, the coordinator from its journal), ends with the in-process study's record, bit for
// bit. Among the windows is the one where every agent has learned kRep and the coordinator's
// journal does not hold it yet (a journal write that fails lands there): the coordinator
// resumes at kRep, and the agents answer its re-run with what they applied the first time.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/network_run.h"

namespace dlc {
namespace {

using std::chrono::milliseconds;
using test::NetworkProcesses;
using test::Victim;

constexpr int kRepetitions = 4;
// The repetition whose windows are enumerated: its agents' writes overwrite a slot in place
// (repetitions 1 and 2 create the slots).
constexpr int kRep = 3;

// Example 1 with p = 10 (a duration of 0.2 s): every window of a repetition in a second.
Scenario Small(const std::string& mode) {
  std::vector<std::string> overrides = {"duration=0.2", "protocol.mode=" + mode};
  // Batch on the clock, so that windows fall while the table plays.
  if (mode == "batch") overrides.push_back("protocol.time_scale=0.1");
  return test::Example1Study(kRepetitions, overrides);
}

// Where the runs keep their files: each journal append is fdatasynced, so hundreds of runs
// take a second in memory (tmpfs) against tens on a disk.
std::filesystem::path Scratch() {
  return std::filesystem::is_directory("/dev/shm") ? std::filesystem::path("/dev/shm")
                                                   : std::filesystem::temp_directory_path();
}

// No loss, no duplication: the run is one sequence of deliveries, the same up to any kill.
// Latencies (10 us to 3 ms) reorder them; realtime round trips stay well inside T = 20 ms.
InMemoryNetwork::Options Link() {
  InMemoryNetwork::Options link;
  link.min_latency = std::chrono::microseconds(10);
  link.max_latency = std::chrono::microseconds(3000);
  link.seed = 5;
  return link;
}

// The deliveries of repetition kRep in an uninterrupted run: from the one after which the
// journal holds kRep - 1 repetitions to the one after which it holds kRep.
struct Span {
  long first = 0;
  long last = 0;
};

Span RepetitionSpan(const Scenario& scenario) {
  InMemoryNetwork net(Link());
  const test::FreshDir dir("span", Scratch());
  NetworkProcesses run(net, scenario, dir.string());
  Span span;
  net.SetAfterEachDelivery([&] {
    const int journaled = run.coordinator->journal.size();
    if (journaled == kRep - 1 && span.first == 0) span.first = net.delivered();
    if (journaled == kRep && span.last == 0) span.last = net.delivered();
  });
  net.RunUntil([&] { return run.Ended(); }, 1000000);
  EXPECT_GT(span.first, 0);
  EXPECT_GT(span.last, span.first);
  return span;
}

// Runs until the run is over, then, when `restart`, kills what is left, starts everything
// again and runs until that run is over: a process whose durable write throws dies of it (the
// others go on until they give up, as without it), and the disks are freed for the restart.
// Returns the last coordinator's record; expects no process to have failed in the end.
RunRecord RunToTheEnd(InMemoryNetwork& net, const Scenario& scenario, NetworkProcesses& run,
                      bool restart, int* write_failures) {
  const auto run_until_over = [&] {
    for (;;) {
      try {
        net.RunUntil([&] { return run.Ended(); }, 1000000);
        return;
      } catch (const DurableFileError& e) {
        // The process that wrote it dies; which one, its file says.
        ++*write_failures;
        if (e.path() == run.coordinator->journal.path()) {
          run.Kill(Victim::kCoordinator);
        } else {
          bool found = false;
          for (size_t i = 0; i < run.agents.size(); ++i) {
            if (run.memory_disk_full[i] && run.agents[i]) {
              run.agents[i].reset();
              found = true;
            }
          }
          EXPECT_TRUE(found) << e.what();
        }
      }
    }
  };
  run_until_over();
  if (restart) {
    run.Kill(Victim::kEverything);
    run.journal_disk_full = false;
    run.memory_disk_full.assign(run.memory_disk_full.size(), false);
    run.Start(Victim::kEverything);
    run_until_over();
  }
  EXPECT_TRUE(run.coordinator && run.coordinator->endpoint.finished());
  if (!run.coordinator) return RunRecord{};
  EXPECT_EQ(run.coordinator->endpoint.failure(), "");
  if (run.plant) {
    EXPECT_EQ(run.plant->endpoint.failure(), "");
  }
  for (const auto& agent : run.agents) {
    if (agent) {
      EXPECT_EQ(agent->endpoint.failure(), "");
    }
  }
  return test::RecordOf(scenario, run.coordinator->endpoint);
}

// Every agent has learned kRep, and the journal lacks it.
bool AgentsAheadOfTheJournal(const NetworkProcesses& run) {
  for (const auto& agent : run.agents) {
    if (agent->endpoint.learner().memory().completed_repetitions != kRep) return false;
  }
  return run.coordinator->journal.size() == kRep - 1;
}

class CrashWindowsTest : public ::testing::TestWithParam<std::string> {};

TEST_P(CrashWindowsTest, EverythingKilledAfterAnyDeliveryOfARepetitionResumesToTheStudy) {
  const Scenario scenario = Small(GetParam());
  const RunRecord truth = RunInProcessStudy(scenario);
  const Span span = RepetitionSpan(scenario);
  int ahead = 0;
  for (long n = span.first; n <= span.last; ++n) {
    SCOPED_TRACE("killed after delivery " + std::to_string(n) + " of " +
                 std::to_string(span.first) + ".." + std::to_string(span.last));
    InMemoryNetwork net(Link());
    const test::FreshDir dir("kill_" + GetParam(), Scratch());
    NetworkProcesses run(net, scenario, dir.string());
    net.SetAfterEachDelivery([&] {
      if (net.delivered() != n) return;
      if (AgentsAheadOfTheJournal(run)) ++ahead;
      run.Kill(Victim::kEverything);
      net.ScheduleAt(net.now() + milliseconds(30), [&] { run.Start(Victim::kEverything); });
    });
    int failures = 0;
    test::ExpectSameRecord(RunToTheEnd(net, scenario, run, false, &failures), truth);
    if (HasFailure()) return;  // one window's trace is enough
  }
  EXPECT_GT(ahead, 0) << "no window had every agent ahead of the journal";
}

// A full disk at each durable write of repetition kRep: the disk fills after each delivery of
// the repetition, so the next write fails (the agent's outputs or its learned memory, torn
// where overwritten in place; the coordinator's journal), that process dies, the others give
// up in time, and everything started again once there is space ends as the study.
TEST_P(CrashWindowsTest, AFullDiskAtAnyWriteOfARepetitionResumesToTheStudyOnceFreed) {
  const Scenario scenario = Small(GetParam());
  const RunRecord truth = RunInProcessStudy(scenario);
  const Span span = RepetitionSpan(scenario);
  const int last_axis = scenario.num_axes() - 1;
  for (const bool journal : {true, false}) {
    int failures = 0;
    for (long n = span.first; n <= span.last; ++n) {
      SCOPED_TRACE(std::string(journal ? "journal" : "last agent's memory") +
                   " disk full after delivery " + std::to_string(n));
      InMemoryNetwork net(Link());
      const test::FreshDir dir("disk_" + GetParam(), Scratch());
      NetworkProcesses run(net, scenario, dir.string());
      net.SetAfterEachDelivery([&] {
        if (net.delivered() != n) return;
        if (journal) {
          run.journal_disk_full = true;
        } else {
          run.memory_disk_full[last_axis] = true;
        }
      });
      test::ExpectSameRecord(RunToTheEnd(net, scenario, run, true, &failures), truth);
      if (HasFailure()) return;
    }
    // The journal's one write of kRep fails whenever the disk fills before it; the agent's
    // writes (lock-step: 2) fail at least once each.
    EXPECT_GT(failures, 0) << (journal ? "journal" : "memory");
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, CrashWindowsTest,
                         ::testing::Values("lockstep", "realtime", "batch"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace dlc
