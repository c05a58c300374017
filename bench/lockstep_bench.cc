// The lock-step loop over real processes (dlc launch: plant_server, the axis_agents and the
// coordinator on loopback) side by side with a bare LCM ping-pong between two processes, in the
// same run.
//
// 1. Example 1 (two axes, p = 1000) over udpm and over mpudpm, in three pairs of a ping-pong on
//    the same provider and a lock-step run right after it: samples per second and the median
//    of the pairs' ratios of lock-step samples to ping-pong round trips per second. One
//    lock-step sample costs at least one round trip (the plant's outputs out, the agents' inputs
//    back), so the ratio is at most about 1. Each pair also measures the bare fan-out to two
//    echo processes (a ping to each, both answers: a two-axis sample with nothing computed),
//    which is the transport's own ceiling for two axes: its ratio to the ping-pong, and the
//    lock-step's to it.
// 2. Many axes, per LCM provider: a chain of N = 2, 4, 8, 16, 32 subsystems (`dlc scenario
//    chain`, p = 100) over udpm (every process hears every datagram), mpudpm (one multicast port
//    per channel: a process hears only the channels it subscribed to) and tcpq (LCM's Java relay,
//    which forwards each message to its subscribers only; skipped without java), with each
//    provider's ping-pong. Prints a table of samples per second, wall and CPU time per sample,
//    and the exponent b of CPU (and wall) time per sample ≈ a N^b (least squares on log-log).
//    CPU per sample counts every process of the run (and the tcpq relay), from two runs that
//    differ only in their number of repetitions, so start-up cancels out.
//
// Lock-step rates are timed between the coordinator's first and last progress lines, so process
// start-up and the first repetition are not counted. Enters a private network namespace itself.
// Ends with the two figures docs/benchmarks.md quotes, per provider: the ratio of lock-step to
// ping-pong, and the growth exponent of CPU per sample over N = 2…32.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/bench_support.h"
#include "dlc/study/chain_scenario.h"

namespace dlc {
namespace {

// --- many axes, per provider -------------------------------------------------------------------

enum Provider { kUdpm, kMpudpm, kTcpq, kProviders };
const char* const kProviderNames[kProviders] = {"udpm", "mpudpm", "tcpq"};
constexpr int kChainSteps = 100;  // p

// The tcpq relay, started on first use (inside the private namespace) and kept for the run.
bench::TcpqRelay& Relay() {
  static const std::unique_ptr<bench::TcpqRelay> relay = std::make_unique<bench::TcpqRelay>(7700);
  return *relay;
}

// The provider's URL; empty when it cannot run here (tcpq without java).
std::string UrlOf(Provider provider) {
  switch (provider) {
    case kUdpm: return "udpm://239.255.76.67:7667?ttl=0";
    case kMpudpm: return "mpudpm://239.255.76.67:7667?ttl=0";
    case kTcpq: return Relay().available() ? Relay().url() : "";
    case kProviders: break;
  }
  return "";
}

double RelayCpuSeconds(Provider provider) {
  return provider == kTcpq ? Relay().CpuSeconds() : 0.0;
}

struct ChainFigures {
  double samples_per_second = 0, wall_us_per_sample = 0, cpu_us_per_sample = 0;
};
std::map<int, ChainFigures> g_chain[kProviders];  // by N
double g_ping_pong_us[kProviders] = {0, 0, 0};

// Each provider's ping-pong, for the chain's table.
void BM_LcmPingPong(benchmark::State& state) {
  const Provider provider = static_cast<Provider>(state.range(1));  // range(0): round trips
  const std::string url = UrlOf(provider);
  if (url.empty()) {
    state.SkipWithError("tcpq needs java and /usr/share/java/lcm.jar (liblcm-java)");
    return;
  }
  state.SetLabel(kProviderNames[provider]);
  g_ping_pong_us[provider] = 1e6 / bench::RunPingPong(state, url).round_trips_per_second();
}
BENCHMARK(BM_LcmPingPong)
    ->ArgNames({"round_trips", "provider"})
    ->ArgsProduct({{5000}, {kUdpm, kMpudpm, kTcpq}})
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// --- two axes: Example 1 at p = 1000 ------------------------------------------------------------

constexpr int kPairs = 3;  // of a ping-pong and a lock-step run, per provider
double g_two_axes_us[kProviders] = {0, 0, 0};  // wall time per lock-step sample
double g_two_axes_ratio[kProviders] = {0, 0, 0};  // median of the pairs' ratios
// The bare transport's own two-axis sample: a ping to each of two echo processes and both
// answers (PingPongOptions::echoes = 2), as medians of the pairs' ratios: its round trips per
// second to the ping-pong's, and the lock-step's samples per second to its rounds.
double g_fan_out_ratio[kProviders] = {0, 0, 0};
double g_two_axes_to_fan_out[kProviders] = {0, 0, 0};

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// Each iteration is a pair, a ping-pong of 2000 round trips (and a fan-out of 2000 rounds to two
// echo processes) and right after it a lock-step run on the same provider, so that a load coming
// and going on a shared machine falls on all figures of a ratio alike; the ratios printed are
// the medians of the pairs'.
void BM_LockStepLoopTwoAxes(benchmark::State& state) {
  const Provider provider = static_cast<Provider>(state.range(0));
  state.SetLabel(kProviderNames[provider]);
  PingPongOptions ping_pong;
  ping_pong.url = UrlOf(provider);
  ping_pong.round_trips = 2000;
  const std::string extra = " --lcm-url '" + ping_pong.url + "'";
  PingPongOptions fan_out = ping_pong;
  fan_out.echoes = 2;
  long samples = 0;
  double seconds = 0;
  std::vector<double> ratios, fan_out_ratios, to_fan_out;
  for (auto _ : state) {
    const double round_trip_us = MeasureLcmPingPong(ping_pong).MeanRoundTripMicros();
    const double fan_out_us = MeasureLcmPingPong(fan_out).MeanRoundTripMicros();
    const bench::LaunchTiming r = bench::TimeLaunch(6, 1000, extra);
    state.SetIterationTime(r.seconds);
    samples += r.samples;
    seconds += r.seconds;
    const double sample_us = 1e6 * r.seconds / r.samples;
    ratios.push_back(round_trip_us / sample_us);
    fan_out_ratios.push_back(round_trip_us / fan_out_us);
    to_fan_out.push_back(fan_out_us / sample_us);
  }
  g_two_axes_us[provider] = 1e6 * seconds / samples;
  g_two_axes_ratio[provider] = Median(ratios);
  g_fan_out_ratio[provider] = Median(fan_out_ratios);
  g_two_axes_to_fan_out[provider] = Median(to_fan_out);
  state.counters["fan_out_to_ping_pong"] = g_fan_out_ratio[provider];
  state.counters["ratio_to_fan_out"] = g_two_axes_to_fan_out[provider];
  state.counters["samples_per_s"] = samples / seconds;
  state.counters["us_per_sample"] = 1e6 * seconds / samples;
  state.counters["ratio_to_ping_pong"] = g_two_axes_ratio[provider];
}
BENCHMARK(BM_LockStepLoopTwoAxes)
    ->ArgName("provider")
    ->Arg(kUdpm)
    ->Arg(kMpudpm)
    ->Iterations(kPairs)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// The generated chain of N axes, written once per N.
std::string ChainScenarioFile(int axes) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("dlc_lockstep_chain_" + std::to_string(axes) + ".yaml");
  ChainScenarioOptions options;
  options.axes = axes;
  std::ofstream(path) << ChainScenarioText(options);
  return path.string();
}

void BM_LockStepChain(benchmark::State& state) {
  const Provider provider = static_cast<Provider>(state.range(0));
  const int axes = static_cast<int>(state.range(1));
  const std::string url = UrlOf(provider);
  if (url.empty()) {
    state.SkipWithError("tcpq needs java and /usr/share/java/lcm.jar (liblcm-java)");
    return;
  }
  state.SetLabel(kProviderNames[provider]);
  const std::string scenario = ChainScenarioFile(axes);
  const std::string extra = " --lcm-url '" + url + "'";
  // About the same work at every N: fewer repetitions with more axes; 2 for the short run.
  const int long_repetitions = 64 / axes + 2, short_repetitions = 2;
  ChainFigures figures;
  for (auto _ : state) {
    const double relay_before = RelayCpuSeconds(provider);
    const bench::LaunchTiming short_run =
        bench::TimeLaunchOf(scenario, short_repetitions, kChainSteps, extra);
    const double relay_between = RelayCpuSeconds(provider);
    const bench::LaunchTiming long_run =
        bench::TimeLaunchOf(scenario, long_repetitions, kChainSteps, extra);
    const double relay_after = RelayCpuSeconds(provider);
    state.SetIterationTime(long_run.seconds);
    const double extra_cpu = (long_run.cpu_seconds + relay_after - relay_between) -
                             (short_run.cpu_seconds + relay_between - relay_before);
    figures.samples_per_second = long_run.samples / long_run.seconds;
    figures.wall_us_per_sample = 1e6 * long_run.seconds / long_run.samples;
    figures.cpu_us_per_sample = 1e6 * extra_cpu / (long_run.samples - short_run.samples);
  }
  g_chain[provider][axes] = figures;
  state.counters["samples_per_s"] = figures.samples_per_second;
  state.counters["wall_us_per_sample"] = figures.wall_us_per_sample;
  state.counters["cpu_us_per_sample"] = figures.cpu_us_per_sample;
}
BENCHMARK(BM_LockStepChain)
    ->ArgNames({"provider", "axes"})
    ->ArgsProduct({{kUdpm, kMpudpm, kTcpq}, {2, 4, 8, 16, 32}})
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// The CPU growth exponent of `provider`'s chain; 0 with fewer than two N.
double CpuGrowth(int provider) {
  std::vector<double> n, cpu;
  for (const auto& [axes, f] : g_chain[provider]) {
    n.push_back(axes);
    cpu.push_back(f.cpu_us_per_sample);
  }
  return n.size() >= 2 ? bench::LogLogSlope(n, cpu) : 0.0;
}

void PrintChainTable() {
  bool any = false;
  for (const auto& by_axes : g_chain) any = any || !by_axes.empty();
  if (!any) return;
  std::printf("\nlock-step chain, p = %d: samples/s | wall us/sample | CPU us/sample (all processes)\n",
              kChainSteps);
  for (int provider = 0; provider < kProviders; ++provider) {
    if (g_chain[provider].empty()) continue;
    std::printf("%-7s ping-pong %.1f us/round trip\n", kProviderNames[provider],
                g_ping_pong_us[provider]);
    std::vector<double> n, wall;
    for (const auto& [axes, f] : g_chain[provider]) {
      std::printf("  N = %2d: %8.0f samples/s %9.1f us %9.1f us CPU\n", axes,
                  f.samples_per_second, f.wall_us_per_sample, f.cpu_us_per_sample);
      n.push_back(axes);
      wall.push_back(f.wall_us_per_sample);
    }
    if (n.size() >= 2) {
      std::printf("  growth (least squares on log-log): CPU per sample ~ N^%.2f, wall per sample ~ N^%.2f\n",
                  CpuGrowth(provider), bench::LogLogSlope(n, wall));
    }
  }
}

// Per provider, what ran of: lock-step against ping-pong with two axes, and the chain's growth.
void PrintSummary() {
  std::printf("\nsummary (lock-step over processes against the same provider's bare LCM ping-pong):\n");
  for (int provider = 0; provider < kProviders; ++provider) {
    const bool two_axes = g_two_axes_ratio[provider] > 0;
    if (!two_axes && g_chain[provider].size() < 2) continue;
    std::printf("%-7s", kProviderNames[provider]);
    if (two_axes) {
      std::printf(" two axes (Example 1, p = 1000): %.0f samples/s, %.2f x its ping-pong's round "
                  "trips/s (median of %d pairs); the bare fan-out to two echoes: %.2f x the "
                  "ping-pong, lock-step %.2f x the fan-out;",
                  1e6 / g_two_axes_us[provider], g_two_axes_ratio[provider], kPairs,
                  g_fan_out_ratio[provider], g_two_axes_to_fan_out[provider]);
    }
    if (g_chain[provider].size() >= 2) {
      std::printf(" CPU per sample ~ N^%.2f over N = %d..%d", CpuGrowth(provider),
                  g_chain[provider].begin()->first, g_chain[provider].rbegin()->first);
    }
    std::printf("\n");
  }
}

}  // namespace
}  // namespace dlc

int main(int argc, char** argv) {
  const int exit_code = dlc::bench::RunBenchmarksInPrivateNetwork(argc, argv, "lockstep_bench");
  if (exit_code == 0) {
    dlc::PrintChainTable();
    dlc::PrintSummary();
  }
  return exit_code;
}
