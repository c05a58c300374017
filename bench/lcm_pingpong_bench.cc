// A bare LCM ping-pong between two processes over udpm on loopback: the ceiling for any
// protocol that needs one round trip per sample (the lock-step bench prints its ratio to this).
//
// It enters a private network namespace itself (root, or unprivileged user namespaces), so its
// multicast traffic never leaves this process tree; otherwise run it under scripts/in_netns.
#include <benchmark/benchmark.h>

#include "bench/bench_support.h"

namespace dlc {
namespace {

void BM_LcmPingPongUdpmLoopback(benchmark::State& state) {
  const bench::PingPongTotals totals = bench::RunPingPong(state);
  state.counters["retransmissions"] = static_cast<double>(totals.retransmissions);
}
BENCHMARK(BM_LcmPingPongUdpmLoopback)
    ->Arg(5000)
    ->Iterations(3)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// One process pinging N echo processes, each on its own channels, a round ending when all have
// answered: the bare transport's cost of a lock-step sample of N axes (the plant's outputs to N
// agents, their inputs back), per provider: range(1) = N, range(2) = 0 for udpm, 1 for mpudpm.
void BM_LcmFanOutPingPong(benchmark::State& state) {
  const std::string url = state.range(2) == 0 ? "udpm://239.255.76.67:7667?ttl=0"
                                              : "mpudpm://239.255.76.67:7667?ttl=0";
  const bench::PingPongTotals totals =
      bench::RunPingPong(state, url, static_cast<int>(state.range(1)));
  state.counters["retransmissions"] = static_cast<double>(totals.retransmissions);
}
BENCHMARK(BM_LcmFanOutPingPong)
    ->ArgNames({"round_trips", "echoes", "mpudpm"})
    ->ArgsProduct({{5000}, {1, 2, 4}, {0, 1}})
    ->Iterations(3)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dlc

int main(int argc, char** argv) {
  return dlc::bench::RunBenchmarksInPrivateNetwork(argc, argv, "lcm_pingpong_bench");
}
