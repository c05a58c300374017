// Repetitions per second of the three ways to run a study, side by side in one run, for
// Example 1 (a = 5) at p = 50 and p = 1000:
//   in-process: RunInProcessStudy, no messages at all;
//   lockstep:   dlc launch (plant_server, two axis_agents, coordinator over udpm on loopback),
//               every sample a round trip;
//   batch:      the same processes with protocol.mode batch, time_scale 0 (the plant plays each
//               table as fast as it can): one table in and one history out per axis and
//               repetition;
// and the bare LCM ping-pong between two processes, so that a batch repetition can be read in
// round trips. Prints the table and the ratios at the end, and the batch floor measured in the
// same run: what no batch repetition with the agents' memory on disk can go below, two bare
// round trips (START and the table, the history and the report), one durable write of the
// learned record (a slot written in place, one fdatasync, on the disk the runs' memory is on)
// and the in-process repetition (the plant's simulation and the learning themselves); then
// each mode's repetition time and its ratio to that floor. Then the one-host floor: the same
// with the two agents' records written at once on the one disk (as they are when both agents
// run on this machine), against batch, batch over mpudpm and a batch run of 300 repetitions
// (the steady state of a longer run). The process runs are timed between
// the coordinator's first and last progress lines (bench::TimeLaunch). Enters a private network
// namespace itself.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/bench_support.h"
#include "bench/learned_record.h"
#include "dlc/learning/agent_store.h"
#include "dlc/storage/slotted_file.h"
#include "dlc/study/study.h"
#include "dlc/scenario/scenario.h"

namespace dlc {
namespace {

// Repetitions per second by mode and p, and the ping-pong's round trip.
std::map<std::string, std::map<int, double>> g_repetitions_per_second;
double g_round_trip_seconds = 0;
// One durable write of the learned record by p, on the disk of the runs' memory; and two at
// once (two agents on one host, one disk), until both are durable.
std::map<int, double> g_durable_write_seconds;
std::map<int, double> g_two_durable_writes_seconds;

Scenario Example1(int steps, int repetitions) {
  return LoadScenario(DLC_SOURCE_DIR "/scenarios/example1.yaml",
                      {"plant.coupling=5", "sample_time=" + std::to_string(1.0 / steps),
                       "repetitions=" + std::to_string(repetitions)});
}

void BM_InProcessStudy(benchmark::State& state) {
  const int steps = static_cast<int>(state.range(0));
  const int repetitions = 30;
  const Scenario scenario = Example1(steps, repetitions);
  long done = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(RunInProcessStudy(scenario));
    done += repetitions;
  }
  state.counters["repetitions_per_s"] =
      benchmark::Counter(static_cast<double>(done), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_InProcessStudy)->Arg(50)->Arg(1000)->Unit(benchmark::kMillisecond);

// The runs' folder (results, the agents' memory) on the disk: the temporary folder, as
// BM_FloorDurableWrite's, under a name of this benchmark's own (another benchmark running
// beside it on the machine keeps its own).
std::string OnDisk() {
  return (std::filesystem::temp_directory_path() / "dlc_protocol_modes_bench").string();
}

void RunLaunch(benchmark::State& state, const std::string& mode, int repetitions,
               const std::string& extra, const std::string& out_dir = OnDisk()) {
  const int steps = static_cast<int>(state.range(0));
  long timed = 0;
  double seconds = 0;
  for (auto _ : state) {
    const bench::LaunchTiming t = bench::TimeLaunch(repetitions, steps, extra, out_dir);
    state.SetIterationTime(t.seconds);
    timed += t.repetitions;
    seconds += t.seconds;
  }
  state.counters["repetitions_per_s"] = timed / seconds;
  state.counters["ms_per_repetition"] = 1e3 * seconds / timed;
  g_repetitions_per_second[mode][steps] = timed / seconds;
}

void BM_LockStepProcesses(benchmark::State& state) {
  RunLaunch(state, "lockstep", state.range(0) >= 1000 ? 6 : 30, "");
}
BENCHMARK(BM_LockStepProcesses)->Arg(50)->Arg(1000)->Iterations(2)->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// Batch, as fast as the plant plays (time_scale 0). Example 1's learning grows without bound at
// p = 1000 (|u| passes its limits.max_input, 1e20, at repetition 28): the limits are raised
// so that the 30 repetitions run (the time of a repetition does not depend on its numbers).
const char kBatch[] =
    " --set protocol.mode=batch --set protocol.time_scale=0 --set limits.max_input=1e300"
    " --set limits.max_error=1e300";

void BM_BatchProcesses(benchmark::State& state) { RunLaunch(state, "batch", 30, kBatch); }
BENCHMARK(BM_BatchProcesses)->Arg(50)->Arg(1000)->Iterations(2)->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// The same for 300 repetitions (p = 1000 only): the steady state of a longer run, whose
// history.csv grows by 195 KB a repetition while the agents sync.
void BM_BatchProcessesLongRun(benchmark::State& state) {
  RunLaunch(state, "batch, 300 repetitions", 300, kBatch);
}
BENCHMARK(BM_BatchProcessesLongRun)->Arg(1000)->Iterations(1)->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// The same over mpudpm, where each channel has its own multicast port: a process receives only
// the channels it subscribed to (over udpm every process receives every table, history and
// report of the run and drops those it did not ask for).
void BM_BatchProcessesMpudpm(benchmark::State& state) {
  RunLaunch(state, "batch, mpudpm", 30,
            std::string(kBatch) + " --lcm-url 'mpudpm://239.255.76.67:7667?ttl=0'");
}
BENCHMARK(BM_BatchProcessesMpudpm)->Arg(50)->Arg(1000)->Iterations(2)->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// The same with the agents' memory (and the results) in /dev/shm: a tmpfs, where fsync costs
// nothing. The difference to BM_BatchProcesses is what the durable writes per repetition (each
// agent's learned record, one fdatasync; the coordinator's journal, one fdatasync) cost on this
// machine's disk.
void BM_BatchProcessesMemoryOnTmpfs(benchmark::State& state) {
  if (!std::filesystem::is_directory("/dev/shm")) {
    state.SkipWithError("no /dev/shm");
    return;
  }
  RunLaunch(state, "batch, memory on tmpfs", 30, kBatch, "/dev/shm/dlc_launch_bench");
}
BENCHMARK(BM_BatchProcessesMemoryOnTmpfs)->Arg(50)->Arg(1000)->Iterations(2)->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// The floor's durable write: the learned record's bytes at p written in place into a slot (one
// fdatasync), in the folder where bench::TimeLaunch puts the runs' memory; range(1) = 2: two
// such records, each in its own file, written at once by two threads (the two agents of a run
// on one host share its disk), timed until both are durable.
void BM_FloorDurableWrite(benchmark::State& state) {
  namespace fs = std::filesystem;
  const int p = static_cast<int>(state.range(0));
  const bool two = state.range(1) == 2;
  const fs::path dir = fs::temp_directory_path() / "dlc_floor_bench";
  fs::remove_all(dir);
  std::string body;
  {
    const AgentStore store(dir.string(), 0);
    store.SaveLearned(bench::LearnedAt(p));
    body = SlottedFile((dir / "axis0.learned").string()).Load()->body;
  }
  SlottedFile file((dir / "record").string());
  SlottedFile other((dir / "other").string());
  for (SlottedFile* f : {&file, &other}) {
    f->Write(body);
    f->Write(body);  // both slots exist: every further write is one in place, one fdatasync
  }
  // The second writer: waits for a round's number (-1: the end), writes, says it is done.
  std::atomic<int> round{0}, done{0};
  std::thread second;
  if (two) {
    second = std::thread([&] {
      for (int r = 1;; ++r) {
        int now;
        while ((now = round.load()) >= 0 && now < r) std::this_thread::yield();
        if (now < 0) return;
        other.Write(body);
        done.store(r);
      }
    });
  }
  std::vector<double> seconds;
  int r = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    if (two) round.store(++r);
    file.Write(body);
    while (two && done.load() < r) std::this_thread::yield();
    seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  if (two) {
    round.store(-1);
    second.join();
  }
  // The median: one write the disk's flush made slow is not what a repetition pays.
  std::nth_element(seconds.begin(), seconds.begin() + seconds.size() / 2, seconds.end());
  (two ? g_two_durable_writes_seconds : g_durable_write_seconds)[p] = seconds[seconds.size() / 2];
  state.counters["bytes"] = static_cast<double>(fs::file_size(file.slot_paths()[0]));
  state.counters["median_ms"] = 1e3 * seconds[seconds.size() / 2];
  state.SetLabel(dir.parent_path().string());
  fs::remove_all(dir);
}
BENCHMARK(BM_FloorDurableWrite)
    ->ArgNames({"p", "writers"})
    ->ArgsProduct({{50, 1000}, {1, 2}})
    ->Unit(benchmark::kMillisecond);

void BM_LcmPingPongUdpm(benchmark::State& state) {
  g_round_trip_seconds = 1.0 / bench::RunPingPong(state).round_trips_per_second();
}
BENCHMARK(BM_LcmPingPongUdpm)->Arg(5000)->Iterations(2)->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// The in-process rate, read from the benchmark's own counter after the run.
class InProcessRates : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      const std::string name = run.benchmark_name();
      if (name.rfind("BM_InProcessStudy/", 0) != 0) continue;
      const int steps = std::stoi(name.substr(name.find('/') + 1));
      g_repetitions_per_second["in-process"][steps] = run.counters.at("repetitions_per_s");
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

// The batch floor at p = `steps`: two bare round trips, `writes`' durable write at p and the
// in-process repetition, in seconds; 0 when a part of it was filtered out.
double FloorSeconds(int steps, const std::map<int, double>& writes) {
  const double in_process = g_repetitions_per_second["in-process"][steps];
  const auto write = writes.find(steps);
  if (in_process <= 0 || g_round_trip_seconds <= 0 || write == writes.end()) return 0.0;
  return 2 * g_round_trip_seconds + write->second + 1.0 / in_process;
}

// `mode`'s time per repetition at p = `steps` [ms] and its ratio to `floor` [s]; zeros when it
// was filtered out.
std::pair<double, double> MsAndRatio(const char* mode, int steps, double floor) {
  const double rate = g_repetitions_per_second[mode][steps];
  return rate > 0 ? std::pair<double, double>{1e3 / rate, 1.0 / rate / floor}
                  : std::pair<double, double>{0.0, 0.0};
}

}  // namespace
}  // namespace dlc

int main(int argc, char** argv) {
  using dlc::g_repetitions_per_second;
  if (!dlc::InsidePrivateNetworkNamespace()) {
    const std::string error = dlc::EnterPrivateNetworkNamespace();
    if (!error.empty()) {
      std::fprintf(stderr, "protocol_modes_bench: %s\n", error.c_str());
      return 1;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  dlc::InProcessRates reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  std::printf("\nrepetitions per second (Example 1, a = 5; one run, this machine):\n");
  std::printf("%6s %12s %10s %10s %12s %15s %14s %12s %12s\n", "p", "in-process", "lockstep",
              "batch", "batch tmpfs", "batch/lockstep", "in-proc/batch", "batch RTTs",
              "tmpfs RTTs");
  const auto round_trips = [](double repetitions_per_second) {
    return dlc::g_round_trip_seconds > 0 && repetitions_per_second > 0
               ? (1.0 / repetitions_per_second) / dlc::g_round_trip_seconds
               : 0.0;
  };
  for (int steps : {50, 1000}) {
    const double in_process = g_repetitions_per_second["in-process"][steps];
    const double lockstep = g_repetitions_per_second["lockstep"][steps];
    const double batch = g_repetitions_per_second["batch"][steps];
    const double tmpfs = g_repetitions_per_second["batch, memory on tmpfs"][steps];
    if (in_process <= 0 || batch <= 0) continue;  // filtered out
    std::printf("%6d %12.1f %10.1f %10.1f %12.1f %15.1f %14.1f %12.1f %12.1f\n", steps,
                in_process, lockstep, batch, tmpfs, lockstep > 0 ? batch / lockstep : 0.0,
                in_process / batch, round_trips(batch), round_trips(tmpfs));
  }
  std::printf("(batch RTTs: one batch repetition in bare LCM round trips)\n");
  if (dlc::g_round_trip_seconds > 0) {
    std::printf("bare LCM round trip: %.1f us\n", 1e6 * dlc::g_round_trip_seconds);
  }
  // The floor of a batch repetition with the memory on disk, and each mode against it.
  std::printf("\nbatch floor (two bare round trips + one durable write of the learned record "
              "+ the in-process repetition), ms, and each mode's repetition against it:\n");
  std::printf("%6s %9s %9s %9s %9s | %12s %8s %12s %8s %12s %8s\n", "p", "2 RTT", "fdatasync",
              "in-proc", "floor", "batch", "/floor", "batch tmpfs", "/floor", "lockstep",
              "/floor");
  for (int steps : {50, 1000}) {
    const double floor = dlc::FloorSeconds(steps, dlc::g_durable_write_seconds);
    if (floor <= 0) continue;  // filtered out
    const auto [batch_ms, batch_ratio] = dlc::MsAndRatio("batch", steps, floor);
    const auto [tmpfs_ms, tmpfs_ratio] = dlc::MsAndRatio("batch, memory on tmpfs", steps, floor);
    const auto [lockstep_ms, lockstep_ratio] = dlc::MsAndRatio("lockstep", steps, floor);
    std::printf("%6d %9.3f %9.3f %9.3f %9.3f | %12.3f %8.2f %12.3f %8.2f %12.3f %8.2f\n", steps,
                2e3 * dlc::g_round_trip_seconds, 1e3 * dlc::g_durable_write_seconds[steps],
                1e3 / g_repetitions_per_second["in-process"][steps], 1e3 * floor, batch_ms,
                batch_ratio, tmpfs_ms, tmpfs_ratio, lockstep_ms, lockstep_ratio);
  }
  std::printf("(ms per repetition; a ratio of 0: that mode was filtered out)\n");
  // The same floor with the two agents' durable writes at once on this host's one disk, as they
  // are in a run on one machine (on separate machines each agent has a disk of its own).
  std::printf("\none-host floor (the same, with the two agents' records written at once on one "
              "disk), ms, and batch against it:\n");
  std::printf("%6s %12s %9s | %12s %8s %14s %8s %14s %8s\n", "p", "2 fdatasyncs", "floor",
              "batch", "/floor", "batch mpudpm", "/floor", "batch 300 reps", "/floor");
  for (int steps : {50, 1000}) {
    const double floor = dlc::FloorSeconds(steps, dlc::g_two_durable_writes_seconds);
    if (floor <= 0) continue;  // filtered out
    const auto [batch_ms, batch_ratio] = dlc::MsAndRatio("batch", steps, floor);
    const auto [mpudpm_ms, mpudpm_ratio] = dlc::MsAndRatio("batch, mpudpm", steps, floor);
    const auto [long_ms, long_ratio] = dlc::MsAndRatio("batch, 300 repetitions", steps, floor);
    std::printf("%6d %12.3f %9.3f | %12.3f %8.2f %14.3f %8.2f %14.3f %8.2f\n", steps,
                1e3 * dlc::g_two_durable_writes_seconds[steps], 1e3 * floor, batch_ms,
                batch_ratio, mpudpm_ms, mpudpm_ratio, long_ms, long_ratio);
  }
  return 0;
}
