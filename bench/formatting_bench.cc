// What formatting one batch repetition's records costs, at p = 1000, the old way against the new
// in one binary (docs/benchmarks.md, "Batch"; the agent's whole record: agent_store_bench):
//   HexFloat*      p + 1 doubles as FormatHexFloat's text: std::to_chars(hex) with the sign and
//                  "0x" (what it was) against WriteHexFloat (by hand, the same text);
//   HistoryRows*   history.csv's rows of one repetition of 2 axes (2002 rows): every number
//                  formatted against HistoryRowWriter (t and y* reused).
// Report the CPU column: the machine may be shared.

#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "dlc/common/formatted_vector_cache.h"
#include "dlc/common/text_buffer.h"
#include "dlc/records/history_rows.h"
#include "dlc/storage/durable_file.h"

namespace dlc {
namespace {

constexpr int kSteps = 1000;

Eigen::VectorXd Values() { return Eigen::VectorXd::Random(kSteps + 1); }

// FormatHexFloat as it was: std::to_chars's hex form after the sign and "0x".
char* ToCharsHexFloat(double value, char* out) {
  if (std::signbit(value)) *out++ = '-';
  *out++ = '0';
  *out++ = 'x';
  return std::to_chars(out, out + 30, std::fabs(value), std::chars_format::hex).ptr;
}

template <NumberFormat format>
void HexFloats(benchmark::State& state) {
  const Eigen::VectorXd values = Values();
  std::string text;
  for (auto _ : state) {
    text.resize(values.size() * 33);
    char* at = text.data();
    for (const double value : values) {
      at = format(value, at);
      *at++ = '\n';
    }
    text.resize(at - text.data());
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["numbers"] = static_cast<double>(values.size());
}
void BM_HexFloatToChars(benchmark::State& state) { HexFloats<&ToCharsHexFloat>(state); }
void BM_HexFloatByHand(benchmark::State& state) { HexFloats<&WriteHexFloat>(state); }
BENCHMARK(BM_HexFloatToChars)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HexFloatByHand)->Unit(benchmark::kMicrosecond);

// One repetition's reports of 2 axes at p.
std::vector<AxisRepetitionReport> Reports() {
  std::vector<AxisRepetitionReport> reports(2);
  for (int axis = 0; axis < 2; ++axis) {
    AxisRepetitionReport& r = reports[axis];
    r.rep = 17;
    r.axis = axis;
    r.desired = Values();
    r.output = Values();
    r.input = Eigen::VectorXd::Random(kSteps);
  }
  return reports;
}

// history.csv's rows as AppendHistoryRows wrote them (before HistoryRowWriter, kept here as
// the baseline only): every number formatted.
void HistoryRowsAnew(const std::vector<AxisRepetitionReport>& reports, double sample_time,
                     TextBuffer& out) {
  for (const AxisRepetitionReport& report : reports) {
    const int p = static_cast<int>(report.input.size());
    for (int k = 0; k <= p; ++k) {
      out << report.rep << ',' << report.axis << ',' << k << ',' << k * sample_time << ','
          << report.desired(k) << ',' << report.output(k) << ','
          << report.desired(k) - report.output(k) << ',';
      if (k < p) {
        out << report.input(k) << ',' << (report.held.empty() ? 0 : int{report.held[k]});
      } else {
        out << ',';
      }
      out << '\n';
    }
  }
}

void BM_HistoryRowsFormattedAnew(benchmark::State& state) {
  const std::vector<AxisRepetitionReport> reports = Reports();
  for (auto _ : state) {
    TextBuffer out(2002 * 100);
    HistoryRowsAnew(reports, 0.001, out);
    benchmark::DoNotOptimize(out.str().data());
  }
}
void BM_HistoryRowsReusingTexts(benchmark::State& state) {
  const std::vector<AxisRepetitionReport> reports = Reports();
  HistoryRowWriter rows(0.001);
  for (auto _ : state) {
    TextBuffer out(2002 * 100);
    rows.Append(reports, out);
    benchmark::DoNotOptimize(out.str().data());
  }
}
BENCHMARK(BM_HistoryRowsFormattedAnew)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HistoryRowsReusingTexts)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace dlc

BENCHMARK_MAIN();
