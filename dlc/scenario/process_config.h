#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dlc/analysis/learning_forecast.h"
#include "dlc/scenario/scenario.h"

namespace dlc {

/// What each process of a distributed run knows, and all it knows. `dlc split` writes them from
/// a scenario as plant.yaml, `axis<i>.yaml` and coordinator.yaml, so that a run on separate
/// machines is: split once, copy each file to its machine.

/// Axis `axis`'s agent: its own desired trajectory, the sampling, its learning rule and
/// parameters, its own C_i B_i. Nothing of the plant or of other axes.
struct AxisConfig {
  std::string name;  ///< the study's name (Scenario::name)
  std::string source;  ///< the file it was read from (errors name it)
  int axis = 0;  ///< which axis this agent learns, 0-based
  double sample_time = 0.02;  ///< T [s]
  double duration = 1.0;  ///< maneuver length [s]
  AxisSpec spec;  ///< this axis's trajectory, label, C_i B_i and gain
  LearningSpec learning;  ///< the learning rule and its parameters
  /// protocol: the mode, and time_scale (how long a batch agent waits for its history).
  ProtocolSpec protocol;
  /// Its actuator's limit, limits.saturate_input of this axis (0: none): in lock-step, which
  /// sends no history, the agent learns from its input clipped to it, as the plant applied it.
  double saturate_input = 0.0;

  /// p, the samples of one repetition: duration / sample_time.
  int steps() const;
};

/// The coordinator: how many repetitions of how many axes, p and T (to announce them), when to
/// stop early, what to plot. Nothing of the dynamics or of learning.
struct CoordinatorConfig {
  std::string name;  ///< the study's name (Scenario::name)
  std::string title;  ///< the plots' title: the name and the --set options of the split
  std::string source;  ///< the file it was read from (errors name it)
  int repetitions = 51;  ///< number of repetitions to run
  int num_axes = 0;  ///< number of axes (and agents)
  double sample_time = 0.02;  ///< T [s]
  double duration = 1.0;  ///< maneuver length [s]
  double tolerance = 0.0;  ///< stop early once every axis's max|e| is below it (0: never)
  std::vector<int> plot_repetitions;  ///< repetitions drawn in the error-history plots
  PlotFormat plot_format = PlotFormat::kSvg;  ///< the plots' files (plots.format)
  ProtocolSpec protocol;  ///< the mode is announced to every process
  RunLimits limits;       ///< the coordinator stops the run beyond them
  /// Each axis's name and unit, for the progress lines and the plots; empty: generic (LabelOf).
  std::vector<AxisLabel> axis_labels;
  /// What the lifted analysis predicts (ForecastLine, ForecastWarning; dlc split computes it,
  /// knowing the plant): printed at start. Empty when not known (--scenario, or not split).
  std::string forecast;
  /// The forecast's warning (ForecastWarning: learning will diverge); empty when there is
  /// none or it is not known.
  std::string forecast_warning;

  /// p, the samples of one repetition: duration / sample_time.
  int steps() const;
};

/// A plot title naming the study and its --set overrides, e.g. "example1 plant.coupling=5":
/// the same for simulate's, analyze's and the coordinator's plots. Overrides of plots.* (how
/// the results are drawn, not what was studied) are left out.
std::string StudyTitle(const std::string& name, const std::vector<std::string>& overrides);

/// The part of `scenario` that axis `axis`'s agent knows. Throws ScenarioError for an axis the
/// scenario does not have.
AxisConfig AxisConfigOf(const Scenario& scenario, int axis);
/// The part of `scenario` the coordinator knows; `title` as in CoordinatorConfig.
CoordinatorConfig CoordinatorConfigOf(const Scenario& scenario, const std::string& title);

/// Reads an `axis<i>.yaml` (role: axis_agent). Refuses, with one line naming the key and the
/// fix, a file that holds a plant section (an agent knows nothing of the plant), another
/// process's file, unknown keys and everything LoadScenario would refuse in an axis.
AxisConfig LoadAxisConfig(const std::string& path);
/// Reads a plant.yaml: the whole scenario (LoadScenario), which dlc split writes without a
/// role line. Another process's file (role: axis_agent, coordinator) is refused in one line
/// naming whose it is and the file plant_server takes, as the other loaders do.
Scenario LoadPlantConfig(const std::string& path);
/// Reads a coordinator.yaml (role: coordinator), likewise.
CoordinatorConfig LoadCoordinatorConfig(const std::string& path);

/// The files `dlc split` wrote.
struct SplitFiles {
  std::string plant;  ///< path of plant.yaml
  std::vector<std::string> axes;  ///< path of `axis<i>.yaml`, by axis
  std::string coordinator;  ///< path of coordinator.yaml
};

/// Writes plant.yaml (the scenario after `overrides`, with every axis's input_influence from
/// `resolved`), `axis<i>.yaml` and coordinator.yaml into `out_dir` (created if needed); copies
/// trajectory CSVs beside them. `resolved` is LoadScenario(scenario_path, overrides) with the
/// input influences resolved (PrepareStudy); `forecast`, when given, goes into coordinator.yaml
/// (forecast.line, forecast.warning). Throws ScenarioError / std::runtime_error.
SplitFiles WriteSplit(const std::string& scenario_path, const std::vector<std::string>& overrides,
                      const Scenario& resolved, const std::string& out_dir,
                      const std::optional<LearningForecast>& forecast = std::nullopt);

}  // namespace dlc
