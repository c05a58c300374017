// What writing a run's CSVs costs: history.csv of Example 1 at p = 10,000 (51 repetitions,
// 2 axes: 1,020,102 rows, six numbers each), formatted by the formatter it replaced (snprintf
// "%.17g" into a std::string per number, streamed into an ostringstream) and by the TextBuffer
// that WriteHistoryCsv now uses (std::to_chars shortest round-trip), on the same record; and the
// whole WriteHistoryCsv, atomic write and fsync included; and, for scale, the study itself.

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include <benchmark/benchmark.h>

#include "dlc/study/study.h"
#include "dlc/records/run_record.h"

namespace dlc {
namespace {

const std::string kExample1 = std::string(DLC_SOURCE_DIR) + "/scenarios/example1.yaml";

// Example 1 at T = 0.0001 s: p = 10,000. Run once, shared by every benchmark.
const RunRecord& Record() {
  static const RunRecord record =
      RunInProcessStudy(LoadScenario(kExample1, {"sample_time=0.0001"}));
  return record;
}

// The formatter history.csv had before TextBuffer, kept here as the baseline only.
std::string OldFull(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  return buffer;
}

std::string OldHistoryCsv(const RunRecord& record) {
  std::ostringstream out;
  out << "rep,axis,k,t,y_desired,y,error,u\n";
  for (const std::vector<AxisRepetitionReport>& reports : record.repetitions) {
    for (const AxisRepetitionReport& report : reports) {
      const int p = static_cast<int>(report.input.size());
      for (int k = 0; k <= p; ++k) {
        out << report.rep << ',' << report.axis << ',' << k << ','
            << OldFull(k * record.sample_time) << ',' << OldFull(report.desired(k)) << ','
            << OldFull(report.output(k)) << ',' << OldFull(report.desired(k) - report.output(k))
            << ',';
        if (k < p) out << OldFull(report.input(k));
        out << "\n";
      }
    }
  }
  return out.str();
}

void SetCounters(benchmark::State& state, std::size_t bytes) {
  long rows = 0;
  for (const auto& reports : Record().repetitions) {
    for (const AxisRepetitionReport& report : reports) rows += report.desired.size();
  }
  state.counters["rows"] = static_cast<double>(rows);
  state.counters["MB"] = bytes / 1e6;
  state.counters["rows_per_s"] =
      benchmark::Counter(static_cast<double>(rows) * state.iterations(),
                         benchmark::Counter::kIsRate);
}

void BM_HistoryCsvOldSnprintf(benchmark::State& state) {
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = OldHistoryCsv(Record());
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  SetCounters(state, bytes);
}

void BM_HistoryCsvToChars(benchmark::State& state) {
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = HistoryCsv(Record());
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  SetCounters(state, bytes);
}

void BM_WriteHistoryCsvFile(benchmark::State& state) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "dlc_csv_bench_history.csv").string();
  for (auto _ : state) WriteHistoryCsv(Record(), path);
  SetCounters(state, std::filesystem::file_size(path));
  std::filesystem::remove(path);
}

// The study that produces the record, for scale: what the CSVs cost against it.
void BM_StudyP10000(benchmark::State& state) {
  const Scenario scenario = LoadScenario(kExample1, {"sample_time=0.0001"});
  for (auto _ : state) {
    const RunRecord record = RunInProcessStudy(scenario);
    benchmark::DoNotOptimize(record.repetitions.back().back().max_abs_error);
  }
}

BENCHMARK(BM_StudyP10000)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_HistoryCsvOldSnprintf)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_HistoryCsvToChars)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_WriteHistoryCsvFile)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace
}  // namespace dlc

BENCHMARK_MAIN();
