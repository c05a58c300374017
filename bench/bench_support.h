#pragma once

// What the LCM benchmarks share: the bare ping-pong measurement loop and a main() that first
// moves the process into a private network namespace. Header-only: every bench/*_bench.cc is
// its own program (bench/CMakeLists.txt).

#include <cstdio>
#include <string>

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
