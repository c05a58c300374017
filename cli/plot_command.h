#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dlc/common/plot_format.h"

namespace dlc {

/// What `dlc plot` draws.
struct PlotOptions {
  /// One: a dlc simulate or dlc launch --out folder (errors.csv, history.csv), whose plots are
  /// drawn again. Several: runs of the same axes, compared (errors.csv and axes.csv only).
  std::vector<std::string> run_dirs;
  /// The repetitions of the error-history plots: numbers from 1, or "last"; numbers beyond the
  /// run are skipped. Empty: the scenario default, 1, 2, 3, 5, 10 and the last.
  std::vector<std::string> repetitions;
  PlotFormat format = PlotFormat::kSvg;
  std::string title;    ///< empty: the run folder's name, or "comparison" for several
  std::string out_dir;  ///< empty: the one run's folder (several runs need one)
};

/// `dlc plot RUN_DIR [--repetitions 1,2,last] [--format svg|png] [--title T] [--out DIR]`: draws
/// a finished run's plots again from its CSVs (ReadRunRecord(), WritePlots()), e.g. after a
/// sweep run with --no-plots, or with other repetitions or another format; prints "wrote PATH"
/// per plot. From the same numbers, repetitions and title it draws the very files the run drew.
/// With several run folders and --out DIR it compares them instead (WriteComparisonPlots()):
/// DIR/error_per_repetition_axis<i> for each axis, max|e| and rms e per repetition of every run,
/// each named by its folder's name, read from errors.csv and axes.csv alone (ReadRunErrors()),
/// so runs whose history.csv was left out compare too.
/// Throws ScenarioError for a bad repetition, for several runs without --out or with
/// --repetitions (a comparison draws no error history); std::runtime_error (naming the file and
/// line) for a folder that is not a run's, and for runs that cannot be compared (their axes
/// differ, two folders of the same name), naming them.
void RunPlot(const PlotOptions& options);

/// `spec`'s items as numbers, "last" as kLastRepetition. Throws ScenarioError naming a bad item.
std::vector<int> ParsePlotRepetitions(const std::vector<std::string>& spec);
inline constexpr int kLastRepetition = 0;
/// Those of a run of `total` repetitions: kLastRepetition is `total`, numbers beyond it dropped,
/// sorted and unique (PlotRepetitionsWithin()); none asked: DefaultPlotRepetitions(total).
std::vector<int> ResolvePlotRepetitions(std::vector<int> parsed, int total);

}  // namespace dlc
