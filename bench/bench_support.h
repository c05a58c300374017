#pragma once

// What the LCM benchmarks share: the bare ping-pong measurement loop and a main() that first
// moves the process into a private network namespace. Header-only: every bench/*_bench.cc is
// its own program (bench/CMakeLists.txt).

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "transport/ping_pong.h"
#include "transport/private_netns.h"

namespace dlc {
namespace bench {

/// Totals over a benchmark's iterations of MeasureLcmPingPong.
struct PingPongTotals {
  long round_trips = 0;
  long retransmissions = 0;
  double seconds = 0;
  double round_trips_per_second() const { return round_trips / seconds; }
};

/// The body of a ping-pong benchmark with manual time: each iteration measures
/// state.range(0) round trips. Sets the counters round_trips_per_s and us_per_round_trip.
inline PingPongTotals RunPingPong(benchmark::State& state) {
  PingPongOptions options;
  options.round_trips = static_cast<int>(state.range(0));
  PingPongTotals totals;
  for (auto _ : state) {
    const PingPongResult result = MeasureLcmPingPong(options);
    state.SetIterationTime(result.seconds);
    totals.round_trips += result.round_trips;
    totals.retransmissions += result.retransmissions;
    totals.seconds += result.seconds;
  }
  state.counters["round_trips_per_s"] = totals.round_trips_per_second();
  state.counters["us_per_round_trip"] = 1e6 * totals.seconds / totals.round_trips;
  return totals;
}

/// What one timed `dlc launch` did between the coordinator's first and last progress lines (so
/// that process start-up and the first repetition are not counted).
struct LaunchTiming {
  int repetitions = 0;  ///< timed: all but the first
  long samples = 0;     ///< timed repetitions x (p + 1)
  double seconds = 0;
};

/// Runs `dlc launch` (the dlc beside this program) of Example 1 with a = 5, T = 1/steps and
/// `repetitions`, no plots, plus `extra` (e.g. " --set protocol.mode=batch"), its results and
/// the agents' memory in `out_dir` (default: a folder in the temporary directory), and times
/// its progress lines. Throws std::runtime_error with the transcript when it fails.
inline LaunchTiming TimeLaunch(int repetitions, int steps, const std::string& extra = "",
                               std::filesystem::path out_dir = {}) {
  namespace fs = std::filesystem;
  using Clock = std::chrono::steady_clock;
  const fs::path bin = fs::read_symlink("/proc/self/exe").parent_path();
  const fs::path out =
      out_dir.empty() ? fs::temp_directory_path() / "dlc_launch_bench" : out_dir;
  const std::string command =
      (bin / "dlc").string() + " launch " DLC_SOURCE_DIR "/scenarios/example1.yaml" +
      " --set plant.coupling=5 --set sample_time=" + std::to_string(1.0 / steps) +
      " --set repetitions=" + std::to_string(repetitions) + " --no-plots" + extra + " --out " +
      out.string() + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("cannot run " + command);
  std::vector<Clock::time_point> progress;
  char line[4096];
  std::string transcript;
  while (std::fgets(line, sizeof line, pipe) != nullptr) {
    transcript += line;
    if (std::string(line).rfind("rep ", 0) == 0) progress.push_back(Clock::now());
  }
  const int status = ::pclose(pipe);
  fs::remove_all(out);
  if (status != 0 || static_cast<int>(progress.size()) != repetitions || repetitions < 2) {
    throw std::runtime_error("dlc launch failed:\n" + transcript);
  }
  LaunchTiming timing;
  timing.repetitions = repetitions - 1;
  timing.samples = static_cast<long>(repetitions - 1) * (steps + 1);
  timing.seconds = std::chrono::duration<double>(progress.back() - progress.front()).count();
  return timing;
}

/// main() of an LCM benchmark program: enters a private network namespace unless already
/// inside one (scripts/in_netns), so that its multicast traffic stays in this process tree,
/// then runs the registered benchmarks. Returns the exit code: 1, with one line on stderr
/// starting with `program`, when the namespace cannot be entered or an argument is unknown.
/// Precondition: no thread has started yet (see EnterPrivateNetworkNamespace).
inline int RunBenchmarksInPrivateNetwork(int argc, char** argv, const char* program) {
  if (!InsidePrivateNetworkNamespace()) {
    const std::string error = EnterPrivateNetworkNamespace();
    if (!error.empty()) {
      std::fprintf(stderr, "%s: %s\n", program, error.c_str());
      return 1;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace bench
}  // namespace dlc
