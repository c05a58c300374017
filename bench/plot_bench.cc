// What a run's plots cost when drawn in-process (WritePlots: the SVG text and its files), for
// the records `dlc simulate` draws: Example 2 (3 plots of 11-point lines), the three-axis chain
// (4 plots), and Example 1 at p = 100,000 (3 repetitions: lines of 100,001 samples, thinned to
// what the plot's pixel columns show); and the study itself for scale. Each study runs once.

#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "dlc/study/study.h"
#include "dlc/records/run_record.h"

namespace dlc {
namespace {

const std::string kScenarios = std::string(DLC_SOURCE_DIR) + "/scenarios/";

const RunRecord& Example2() {
  static const RunRecord record = RunInProcessStudy(LoadScenario(kScenarios + "example2.yaml"));
  return record;
}
const RunRecord& Chain() {
  static const RunRecord record =
      RunInProcessStudy(LoadScenario(kScenarios + "three_axis_chain.yaml"));
  return record;
}
const RunRecord& Example1LongManeuver() {
  static const RunRecord record = RunInProcessStudy(LoadScenario(
      kScenarios + "example1.yaml", {"plant.coupling=5", "sample_time=0.00001", "repetitions=3"}));
  return record;
}

void Plots(benchmark::State& state, const RunRecord& record) {
  const std::string dir =
      (std::filesystem::temp_directory_path() / "dlc_plot_bench").string();
  size_t plots = 0;
  for (auto _ : state) {
    plots = WritePlots(record, {1, 2, 3, 5, 10, static_cast<int>(record.repetitions.size())}, dir,
                       "bench")
                .size();
  }
  state.counters["plots"] = static_cast<double>(plots);
  std::filesystem::remove_all(dir);
}

void BM_PlotsExample2(benchmark::State& state) { Plots(state, Example2()); }
void BM_PlotsThreeAxisChain(benchmark::State& state) { Plots(state, Chain()); }
void BM_PlotsExample1P100000(benchmark::State& state) { Plots(state, Example1LongManeuver()); }

void BM_StudyExample2(benchmark::State& state) {
  const Scenario scenario = LoadScenario(kScenarios + "example2.yaml");
  for (auto _ : state) benchmark::DoNotOptimize(RunInProcessStudy(scenario));
}

BENCHMARK(BM_PlotsExample2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlotsThreeAxisChain)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlotsExample1P100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StudyExample2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dlc

BENCHMARK_MAIN();
