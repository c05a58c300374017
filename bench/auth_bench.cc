// What authentication costs (dlc keys, --keys), in one run:
// 1. Per message: tagging and checking an axis_input_t with its link key (HMAC-SHA256) and a
//    repetition_t with the coordinator's signature (Ed25519), as AuthenticatingBus does.
// 2. Per lock-step sample: Example 1 (two axes, p = 1000) over udpm with and without a key
//    set; prints both rates and the cost per sample (1/rate_keys − 1/rate_plain).
// Enters a private network namespace itself.
#include <cstdio>
#include <filesystem>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/bench_support.h"
#include "dlc/axis_input_t.hpp"
#include "dlc/repetition_t.hpp"
#include "dlc/protocol/key_set.h"
#include "dlc/transport/message_auth.h"

namespace dlc {
namespace {

double g_rate[2] = {0, 0};  // samples per second without / with keys

template <class Msg>
std::vector<std::uint8_t> Encoded() {
  Msg message{};
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(message.getEncodedSize()));
  message.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

// Arg 0: link (axis_input_t on AXIS0_INPUT); 1: signature (repetition_t on DLC_REPETITION).
void BM_TagAndCheck(benchmark::State& state) {
  const std::vector<KeyFile> keys = MakeKeySet(2);
  const bool signature = state.range(0) == 1;
  const std::string channel = signature ? "DLC_REPETITION" : "AXIS0_INPUT";
  const ChannelKey key = PolicyFor(signature ? keys[0] : keys[2]).channels.at(channel).key;
  std::vector<std::uint8_t> bytes =
      signature ? Encoded<repetition_t>() : Encoded<axis_input_t>();
  for (auto _ : state) {
    WriteTag(channel, key, bytes.data(), bytes.size());
    if (!HasValidTag(channel, key, bytes.data(), bytes.size())) state.SkipWithError("bad tag");
    benchmark::ClobberMemory();
  }
  state.SetLabel(signature ? "Ed25519, repetition_t" : "HMAC-SHA256, axis_input_t");
  state.counters["bytes"] = static_cast<double>(bytes.size());
}
BENCHMARK(BM_TagAndCheck)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Arg 0: no keys; 1: a key set.
void BM_LockStepTwoAxes(benchmark::State& state) {
  namespace fs = std::filesystem;
  const bool keys = state.range(0) == 1;
  const fs::path dir = fs::temp_directory_path() / "dlc_auth_bench_keys";
  std::string extra;
  if (keys) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const KeyFile& file : MakeKeySet(2)) WriteKeyFile(KeyPath(dir.string(), file.role), file);
    extra = " --keys " + dir.string();
  }
  long samples = 0;
  double seconds = 0;
  for (auto _ : state) {
    const bench::LaunchTiming r = bench::TimeLaunch(6, 1000, extra);
    state.SetIterationTime(r.seconds);
    samples += r.samples;
    seconds += r.seconds;
  }
  fs::remove_all(dir);
  g_rate[keys ? 1 : 0] = samples / seconds;
  state.counters["samples_per_s"] = samples / seconds;
  state.counters["us_per_sample"] = 1e6 * seconds / samples;
}
BENCHMARK(BM_LockStepTwoAxes)
    ->Arg(0)
    ->Arg(1)
    ->Iterations(3)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dlc

int main(int argc, char** argv) {
  const int exit_code = dlc::bench::RunBenchmarksInPrivateNetwork(argc, argv, "auth_bench");
  if (exit_code == 0 && dlc::g_rate[0] > 0 && dlc::g_rate[1] > 0) {
    std::printf("lock-step, two axes: %.0f samples/s without keys, %.0f with: %.1f us more per "
                "sample (%.2fx the time)\n",
                dlc::g_rate[0], dlc::g_rate[1], 1e6 / dlc::g_rate[1] - 1e6 / dlc::g_rate[0],
                dlc::g_rate[0] / dlc::g_rate[1]);
  }
  return exit_code;
}
