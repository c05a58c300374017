// Repetitions per second of the three ways to run a study, side by side in one run, for
// Example 1 (a = 5) at p = 50 and p = 1000:
//   in-process: RunInProcessStudy, no messages at all;
//   lockstep:   dlc launch (plant_server, two axis_agents, coordinator over udpm on loopback),
//               every sample a round trip;
//   batch:      the same processes with protocol.mode batch, time_scale 0 (the plant plays each
//               table as fast as it can): one table in and one history out per axis and
//               repetition;
// and the bare LCM ping-pong between two processes, so that a batch repetition can be read in
// round trips. Prints the table and the ratios at the end. The process runs are timed between
// the coordinator's first and last progress lines (bench::TimeLaunch). Enters a private network
// namespace itself.
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include <benchmark/benchmark.h>

#include "bench/bench_support.h"
#include "dlc/study/study.h"
#include "dlc/scenario/scenario.h"

namespace dlc {
namespace {

// Repetitions per second by mode and p, and the ping-pong's round trip.
std::map<std::string, std::map<int, double>> g_repetitions_per_second;
double g_round_trip_seconds = 0;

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

void RunLaunch(benchmark::State& state, const std::string& mode, int repetitions,
               const std::string& extra, const std::string& out_dir = "") {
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

void BM_BatchProcesses(benchmark::State& state) {
  RunLaunch(state, "batch", 30, " --set protocol.mode=batch --set protocol.time_scale=0");
}
BENCHMARK(BM_BatchProcesses)->Arg(50)->Arg(1000)->Iterations(2)->UseManualTime()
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
  RunLaunch(state, "batch, memory on tmpfs", 30,
            " --set protocol.mode=batch --set protocol.time_scale=0", "/dev/shm/dlc_launch_bench");
}
BENCHMARK(BM_BatchProcessesMemoryOnTmpfs)->Arg(50)->Arg(1000)->Iterations(2)->UseManualTime()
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
    if (in_process <= 0 || lockstep <= 0 || batch <= 0) continue;  // filtered out
    std::printf("%6d %12.1f %10.1f %10.1f %12.1f %15.1f %14.1f %12.1f %12.1f\n", steps,
                in_process, lockstep, batch, tmpfs, batch / lockstep, in_process / batch,
                round_trips(batch), round_trips(tmpfs));
  }
  std::printf("(batch RTTs: one batch repetition in bare LCM round trips)\n");
  if (dlc::g_round_trip_seconds > 0) {
    std::printf("bare LCM round trip: %.1f us\n", 1e6 * dlc::g_round_trip_seconds);
  }
  return 0;
}
