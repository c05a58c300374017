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

}  // namespace
}  // namespace dlc

int main(int argc, char** argv) {
  return dlc::bench::RunBenchmarksInPrivateNetwork(argc, argv, "lcm_pingpong_bench");
}
