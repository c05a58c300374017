#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "dlc/scenario/scenario.h"
#include "dlc/scenario/yaml_view.h"

namespace dlc {

// The readers of a scenario's parts, shared by the scenario (scenario.h) and by the
// per-process configurations dlc split writes (process_config.h), so that a key means the same
// and fails with the same line in both. Each fails through the view's Reporter (ScenarioError
// naming the key and the fix).

/// One axis map (trajectory or trajectory_csv, offset, scale, input_influence, gain, learning
/// matrix or column, name, unit). A relative trajectory_csv is relative to `source_path`'s
/// folder; name and unit default to `default_label`'s.
AxisSpec ReadAxis(const MapView& axis, const std::string& source_path,
                  const AxisLabel& default_label);
/// Refuses, naming the key, `input_influence: identify` where it cannot apply: with a rule
/// that derives no gain from C_iB_i (NeedsInputInfluence) or beside `gain`. `axis` is the map
/// ReadAxis read `spec` from.
void CheckIdentification(const MapView& axis, const AxisSpec& spec, const LearningSpec& learning);
/// A name or unit key of `map` (AxisLabelProblem() refused, naming the key), or `fallback`.
std::string ReadAxisLabelText(const MapView& map, const std::string& key, bool is_unit,
                              const std::string& fallback);
/// The learning map (rule, eigenvalue, initial_input, output, refuse_unstable, require).
LearningSpec ReadLearning(const MapView& learning);
/// plots.repetitions' default for a run of `repetitions`: 1, 2, 3, 5, 10 and the last.
std::vector<int> DefaultPlotRepetitions(int repetitions);
/// `chosen` without the numbers beyond `repetitions`, sorted, each once.
std::vector<int> PlotRepetitionsWithin(std::vector<int> chosen, int repetitions);
/// plots.repetitions of a run that ended after `run` of its `planned` repetitions (at the
/// tolerance, a limit): `last`, read as `planned`, becomes `run`; sorted, each once.
std::vector<int> PlotRepetitionsOfRun(std::vector<int> chosen, int planned, int run);
/// plots.repetitions (`plots` may be null: the default list), numbers beyond `repetitions`
/// skipped, sorted, unique.
std::vector<int> ReadPlotRepetitions(const MapView* plots, int repetitions,
                                     const Reporter& reporter);
/// The plots map of `top` (`repetitions`, `format`), or the default list when it is absent.
std::vector<int> ReadPlots(const MapView& top, int repetitions);
/// plots.format of `top`: svg (the default) or png.
PlotFormat ReadPlotFormat(const MapView& top);
/// The protocol map of `top` (mode, time_scale), or the defaults (lockstep) when absent. Refuses
/// time_scale < 0, and realtime with time_scale 0 (a clock needs a period).
ProtocolSpec ReadProtocol(const MapView& top);
/// The limits map of `top` (max_error, max_input, each >= 0; 0 is no limit), or none.
RunLimits ReadLimits(const MapView& top);
/// sample_time and duration (defaults: the values passed in), checked: both > 0 and duration a
/// whole number of samples.
void ReadSampling(const MapView& top, double& sample_time, double& duration);
/// repetitions (>= 1), the sampling (ReadSampling) and tolerance (>= 0).
void ReadRunKeys(const MapView& top, int& repetitions, double& sample_time, double& duration,
                 double& tolerance);
/// The file a scenario at `scenario_path` names `file`: `file` itself when absolute, else
/// relative to the scenario's folder (trajectory_csv, plant.model).
std::string BesideScenario(const std::string& scenario_path, const std::string& file);
/// The file name without folder and extension: a study's default name.
std::string Stem(const std::string& path);
/// Loads `path` as YAML and checks it is a map; `kind` ("scenario", "configuration") and
/// `example_keys` ("(name, plant, axes, ...)") word the errors.
YAML::Node LoadYamlMap(const std::string& path, const std::string& kind,
                       const std::string& example_keys);

/// A scenario file's YAML after the `--set` overrides, before validation (LoadScenario reads
/// it; dlc split writes it out again).
YAML::Node LoadScenarioTree(const std::string& path, const std::vector<std::string>& overrides);

}  // namespace dlc
