#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dlc/common/plot_format.h"

namespace dlc {

/// What `dlc plot` draws.
struct PlotOptions {
  std::string run_dir;  ///< a dlc simulate or dlc launch --out folder (errors.csv, history.csv)
  /// The repetitions of the error-history plots: numbers from 1, or "last"; numbers beyond the
  /// run are skipped. Empty: the scenario default, 1, 2, 3, 5, 10 and the last.
  std::vector<std::string> repetitions;
  PlotFormat format = PlotFormat::kSvg;
  std::string title;    ///< empty: the run folder's name
  std::string out_dir;  ///< empty: run_dir
};

/// `dlc plot RUN_DIR [--repetitions 1,2,last] [--format svg|png] [--title T] [--out DIR]`: draws
/// a finished run's plots again from its CSVs (ReadRunRecord(), WritePlots()), e.g. after a
/// sweep run with --no-plots, or with other repetitions or another format; prints "wrote PATH"
/// per plot. From the same numbers, repetitions and title it draws the very files the run drew.
/// Throws ScenarioError for a bad repetition, std::runtime_error (naming the file and line) for
/// a folder that is not a run's.
void RunPlot(const PlotOptions& options);

/// `spec`'s items as numbers, "last" as kLastRepetition. Throws ScenarioError naming a bad item.
std::vector<int> ParsePlotRepetitions(const std::vector<std::string>& spec);
inline constexpr int kLastRepetition = 0;
/// Those of a run of `total` repetitions: kLastRepetition is `total`, numbers beyond it dropped,
/// sorted and unique (PlotRepetitionsWithin()); none asked: DefaultPlotRepetitions(total).
std::vector<int> ResolvePlotRepetitions(std::vector<int> parsed, int total);

}  // namespace dlc
