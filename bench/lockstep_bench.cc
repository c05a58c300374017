// The lock-step loop over real processes (dlc launch: plant_server, two axis_agents and the
// coordinator over udpm on loopback) side by side with a bare LCM ping-pong between two
// processes, in the same run; prints samples per second, round trips per second and the ratio.
// One lock-step sample costs at least one round trip (the plant's outputs out, both agents'
// inputs back), so the ratio is at most about 1.
//
// The lock-step rate is timed between the coordinator's first and last progress lines, so
// process start-up and the first repetition are not counted. Scenario: Example 1 with
// T = 0.001 s (p = 1000 samples per repetition). Enters a private network namespace itself.
#include <cstdio>

#include <benchmark/benchmark.h>

#include "bench/bench_support.h"

namespace dlc {
namespace {

double g_samples_per_second = 0;
double g_round_trips_per_second = 0;

void BM_LockStepLoopTwoAxesUdpm(benchmark::State& state) {
  long samples = 0;
  double seconds = 0;
  for (auto _ : state) {
    const bench::LaunchTiming r = bench::TimeLaunch(static_cast<int>(state.range(0)), 1000);
    state.SetIterationTime(r.seconds);
    samples += r.samples;
    seconds += r.seconds;
  }
  g_samples_per_second = samples / seconds;
  state.counters["samples_per_s"] = g_samples_per_second;
  state.counters["us_per_sample"] = 1e6 * seconds / samples;
}
BENCHMARK(BM_LockStepLoopTwoAxesUdpm)
    ->Arg(6)
    ->Iterations(2)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

void BM_LcmPingPongUdpm(benchmark::State& state) {
  g_round_trips_per_second = bench::RunPingPong(state).round_trips_per_second();
}
BENCHMARK(BM_LcmPingPongUdpm)->Arg(5000)->Iterations(2)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dlc

int main(int argc, char** argv) {
  const int exit_code = dlc::bench::RunBenchmarksInPrivateNetwork(argc, argv, "lockstep_bench");
  if (exit_code == 0 && dlc::g_samples_per_second > 0 && dlc::g_round_trips_per_second > 0) {
    std::printf("lock-step: %.0f samples/s, bare LCM ping-pong: %.0f round trips/s, ratio %.2f\n",
                dlc::g_samples_per_second, dlc::g_round_trips_per_second,
                dlc::g_samples_per_second / dlc::g_round_trips_per_second);
  }
  return exit_code;
}
