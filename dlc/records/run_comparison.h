#pragma once

#include <string>
#include <vector>

#include "dlc/common/plot_format.h"
#include "dlc/records/run_record.h"

namespace dlc {

/// One run among those compared: what its lines are called in the legends and its record (only
/// each report's max_abs_error and rms_error are drawn, so ReadRunErrors() is enough).
struct ComparedRun {
  std::string name;  ///< the legend entry, e.g. the run folder's name
  RunRecord record;  ///< at least one repetition
};

/// Several runs of the same axes side by side (`dlc plot RUN_DIR RUN_DIR...`): for each axis i,
/// `dir/error_per_repetition_axis<i>` with two panels, max_k |e(k)| and rms_k e(k) against the
/// repetition on a log scale, one line per run in the order given (a run shorter than another
/// ends where it stopped; exact zeros, which have no logarithm, are left out). The y axes name
/// the axis and its unit (LabelOf()), the title is `title` followed by the axis. Written as .svg
/// or .png like WritePlots(), each atomically; returns the files written.
///
/// Throws std::invalid_argument, writing nothing, for fewer than two runs, a run without
/// repetitions, two runs of the same name (their lines could not be told apart), or runs that
/// differ in their axes (their number, or an axis's name or unit: lines of different quantities
/// on one axis would mislead), naming the runs and what differs; std::runtime_error as
/// WritePlots() when a file cannot be written or rendered.
std::vector<std::string> WriteComparisonPlots(const std::vector<ComparedRun>& runs,
                                              const std::string& dir, const std::string& title,
                                              PlotFormat format = PlotFormat::kSvg);

}  // namespace dlc
