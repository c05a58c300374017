#include "dlc/records/run_comparison.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "dlc/common/axis_label.h"
#include "dlc/plot/figure.h"
#include "dlc/plot/figure_file.h"
#include "dlc/storage/durable_file.h"

namespace dlc {
namespace {

namespace fs = std::filesystem;

// The labels runs are compared under: the first run's, which every other must share.
std::vector<AxisLabel> CommonLabels(const std::vector<ComparedRun>& runs) {
  if (runs.size() < 2) {
    throw std::invalid_argument("a comparison needs at least two runs, got " +
                                std::to_string(runs.size()));
  }
  const ComparedRun& first = runs.front();
  std::vector<AxisLabel> labels;
  for (int axis = 0; axis < first.record.num_axes; ++axis) {
    labels.push_back(LabelOf(first.record.axis_labels, axis));
  }
  for (size_t i = 0; i < runs.size(); ++i) {
    const ComparedRun& run = runs[i];
    if (run.record.repetitions.empty()) {
      throw std::invalid_argument("run " + run.name + " has no repetitions to compare");
    }
    for (size_t j = 0; j < i; ++j) {
      if (runs[j].name == run.name) {
        throw std::invalid_argument("two runs are named " + run.name +
                                    ": their lines could not be told apart");
      }
    }
    if (run.record.num_axes != first.record.num_axes) {
      throw std::invalid_argument("run " + run.name + " has " +
                                  std::to_string(run.record.num_axes) + " axes, run " +
                                  first.name + " " + std::to_string(first.record.num_axes) +
                                  ": only runs of the same axes can be compared");
    }
    for (int axis = 0; axis < run.record.num_axes; ++axis) {
      const AxisLabel label = LabelOf(run.record.axis_labels, axis);
      if (!(label == labels[axis])) {
        throw std::invalid_argument(
            "axis " + std::to_string(axis) + " is " + WithUnit(label.name, label.unit) +
            " in run " + run.name + " but " + WithUnit(labels[axis].name, labels[axis].unit) +
            " in run " + first.name + ": only runs of the same axes can be compared");
      }
    }
  }
  return labels;
}

// One panel: `quantity` (a report's max_abs_error or rms_error) of `axis` per repetition, a line
// per run.
PlotPanel ComparisonPanel(const std::vector<ComparedRun>& runs, int axis,
                          double AxisRepetitionReport::*quantity, const std::string& y_label) {
  PlotPanel panel;
  panel.y_label = y_label;
  panel.y_scale = PlotScale::kLog;
  size_t longest = 0;
  for (const ComparedRun& run : runs) {
    PlotSeries series{run.name, {}, {}};
    for (size_t r = 0; r < run.record.repetitions.size(); ++r) {
      series.x.push_back(static_cast<double>(r + 1));
      series.y.push_back(run.record.repetitions[r][axis].*quantity);
    }
    longest = std::max(longest, run.record.repetitions.size());
    panel.series.push_back(std::move(series));
  }
  panel.x_min = 0.5;
  panel.x_max = longest + 0.5;
  return panel;
}

}  // namespace

std::vector<std::string> WriteComparisonPlots(const std::vector<ComparedRun>& runs,
                                              const std::string& dir, const std::string& title,
                                              PlotFormat format) {
  const std::vector<AxisLabel> labels = CommonLabels(runs);
  std::vector<Figure> figures;
  std::vector<std::string> stems;
  for (int axis = 0; axis < static_cast<int>(labels.size()); ++axis) {
    Figure figure;
    figure.title = title + " - axis " + std::to_string(axis) + " " + labels[axis].name +
                   ": error per repetition";
    figure.height = 660;  // two panels of the height of error_per_repetition's one
    figure.panels.push_back(ComparisonPanel(runs, axis, &AxisRepetitionReport::max_abs_error,
                                            WithUnit("max_k |e(k)|", labels[axis].unit)));
    figure.panels.push_back(ComparisonPanel(runs, axis, &AxisRepetitionReport::rms_error,
                                            WithUnit("rms_k e(k)", labels[axis].unit)));
    figure.panels.back().x_label = "repetition";  // the panels share it
    figures.push_back(std::move(figure));
    stems.push_back((fs::path(dir) / ("error_per_repetition_axis" + std::to_string(axis))).string());
  }
  fs::create_directories(dir);
  // Atomically, as a run's own plots: a reader never sees half of one.
  return WriteFigures(figures, stems, format,
                      [](const std::string& path, const std::string& content) {
                        WriteFileAtomically(path, content);
                      });
}

}  // namespace dlc
