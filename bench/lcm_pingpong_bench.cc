// A bare LCM ping-pong between two processes over udpm on loopback: the ceiling for any
// protocol that needs one round trip per sample (the lock-step bench prints its ratio to this).
//
// It enters a private network namespace itself (root, or unprivileged user namespaces), so its
// multicast traffic never leaves this process tree; otherwise run it under scripts/in_netns.
#include <cstdio>

#include <benchmark/benchmark.h>

#include "transport/ping_pong.h"
#include "transport/private_netns.h"

namespace dlc {
namespace {

void BM_LcmPingPongUdpmLoopback(benchmark::State& state) {
  PingPongOptions options;
  options.round_trips = static_cast<int>(state.range(0));
  long round_trips = 0;
  long retransmissions = 0;
  double seconds = 0;
  for (auto _ : state) {
    const PingPongResult result = MeasureLcmPingPong(options);
    state.SetIterationTime(result.seconds);
    round_trips += result.round_trips;
    retransmissions += result.retransmissions;
    seconds += result.seconds;
  }
  state.counters["round_trips_per_s"] = round_trips / seconds;
  state.counters["us_per_round_trip"] = 1e6 * seconds / round_trips;
  state.counters["retransmissions"] = static_cast<double>(retransmissions);
}
BENCHMARK(BM_LcmPingPongUdpmLoopback)
    ->Arg(5000)
    ->Iterations(3)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dlc

int main(int argc, char** argv) {
  if (!dlc::InsidePrivateNetworkNamespace()) {
    const std::string error = dlc::EnterPrivateNetworkNamespace();
    if (!error.empty()) {
      std::fprintf(stderr, "lcm_pingpong_bench: %s\n", error.c_str());
      return 1;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
