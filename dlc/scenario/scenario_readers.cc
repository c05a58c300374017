#include "dlc/scenario/scenario_readers.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "dlc/scenario/learning_rules.h"
#include "dlc/scenario/scenario_schema.h"
#include "dlc/common/text_format.h"

namespace dlc {
namespace {

const std::vector<std::string> kInitialInputs = {"zero", "desired"};
const std::vector<std::string> kOutputs = {"position", "velocity"};
const std::vector<std::string> kShapes = {"s1", "s2"};
const std::vector<std::string> kRequirements = {"none", "asymptotic", "monotonic"};

}  // namespace

std::string BesideScenario(const std::string& scenario_path, const std::string& file) {
  if (!file.empty() && file.front() == '/') return file;
  const size_t slash = scenario_path.find_last_of('/');
  return (slash == std::string::npos ? std::string() : scenario_path.substr(0, slash + 1)) + file;
}

std::string ReadAxisLabelText(const MapView& map, const std::string& key, bool is_unit,
                              const std::string& fallback) {
  if (!map.Has(key)) return fallback;
  const std::string text = map.String(key, fallback);
  const std::string problem = AxisLabelProblem(text, is_unit);
  if (!problem.empty()) {
    std::string shown = text;  // the error stays one line
    for (char& c : shown) c = static_cast<unsigned char>(c) < 0x20 ? '?' : c;
    map.reporter().Fail(map.key(key), problem + " (got '" + shown + "'); give e.g. " +
                                          (is_unit ? "unit: m, or unit: \"\" for none"
                                                   : "name: r"));
  }
  return text;
}

AxisSpec ReadAxis(const MapView& axis, const std::string& scenario_path,
                  const AxisLabel& default_label) {
  axis.RequireKnownKeys(kAxisKeys);
  const Reporter& reporter = axis.reporter();
  AxisSpec spec;
  spec.label.name = ReadAxisLabelText(axis, "name", /*is_unit=*/false, default_label.name);
  spec.label.unit = ReadAxisLabelText(axis, "unit", /*is_unit=*/true, default_label.unit);
  const bool has_shape = axis.Has("trajectory"), has_csv = axis.Has("trajectory_csv");
  if (has_shape == has_csv) {
    reporter.Fail(axis.path(), has_shape ? "give trajectory or trajectory_csv, not both"
                                         : "needs a desired trajectory: trajectory: s1 (or s2), "
                                           "or trajectory_csv: FILE.csv");
  }
  if (has_shape) {
    const std::string shape = axis.Choice("trajectory", kShapes, "");
    spec.trajectory =
        Trajectory::Shape(shape, axis.Double("offset", 0.0), axis.Double("scale", 1.0));
  } else {
    for (const char* shape_only : {"offset", "scale"}) {
      if (axis.Has(shape_only)) {
        reporter.Fail(axis.key(shape_only),
                      "applies to trajectory shapes only; put it into the CSV values instead");
      }
    }
    const std::string csv = BesideScenario(scenario_path, axis.String("trajectory_csv", ""));
    try {
      spec.trajectory = Trajectory::FromCsv(csv);
    } catch (const std::exception& e) {
      reporter.Fail(axis.key("trajectory_csv"), e.what());
    }
  }
  if (const std::optional<YAML::Node> node = axis.Get("input_influence");
      node && node->IsScalar() && node->Scalar() == AxisSpec::kIdentify) {
    spec.identify_input_influence = true;
  } else if (node) {
    double value = 0.0;
    if (!node->IsScalar() || !YAML::convert<double>::decode(*node, value) ||
        !std::isfinite(value)) {
      reporter.Fail(axis.key("input_influence"),
                    "expected a finite non-zero number or " + std::string(AxisSpec::kIdentify) + ", got " +
                        Describe(*node));
    }
    spec.input_influence = value;
  }
  if (spec.input_influence && *spec.input_influence == 0.0) {
    reporter.Fail(axis.key("input_influence"),
                  "must be non-zero: the gain is (1 - eigenvalue) / input_influence");
  }
  spec.probe = axis.OptionalDouble("probe");
  if (spec.probe && !spec.identify_input_influence) {
    reporter.Fail(axis.key("probe"), "is the probe of input_influence: " +
                                         std::string(AxisSpec::kIdentify) + "; set " +
                                         axis.key("input_influence") + "=" + AxisSpec::kIdentify +
                                         " or drop it");
  }
  if (spec.probe && *spec.probe == 0.0) {
    reporter.Fail(axis.key("probe"), "must be a finite non-zero number (the input added to u(0) "
                                     "to identify C_iB_i), got 0");
  }
  spec.gain = axis.OptionalDouble("gain");
  if (std::optional<YAML::Node> node = axis.Get("learning_matrix")) {
    spec.learning_matrix = axis.Matrix(*node, axis.key("learning_matrix"), MapView::Flat::kReject);
  }
  if (std::optional<YAML::Node> node = axis.Get("learning_column")) {
    spec.learning_column = axis.Vector(*node, axis.key("learning_column"));
  }
  if (std::optional<YAML::Node> node = axis.Get("q_filter")) {
    spec.q_filter = ReadQFilter(MapView(*node, axis.key("q_filter"), reporter));
  }
  return spec;
}

void CheckIdentification(const MapView& axis, const AxisSpec& spec,
                         const LearningSpec& learning) {
  if (!spec.identify_input_influence) return;
  const std::string key = axis.key("input_influence");
  if (!NeedsInputInfluence(learning.rule)) {
    std::vector<std::string> rules;
    for (const LearningRuleDescriptor& rule : LearningRules()) {
      if (NeedsInputInfluence(rule.rule)) rules.push_back(rule.name);
    }
    axis.reporter().Fail(key, std::string(AxisSpec::kIdentify) +
                                  " finds the C_iB_i a gain is derived from, but learning.rule " +
                                  ToString(learning.rule) + " derives none; use it with " +
                                  Join(rules) + ", or give a number");
  }
  if (spec.gain) {
    axis.reporter().Fail(key, std::string(AxisSpec::kIdentify) + " finds C_iB_i for the gain, "
                              "but " + axis.key("gain") + " gives the gain; drop one of them");
  }
}

LearningSpec ReadLearning(const MapView& learning) {
  learning.RequireKnownKeys(kLearningKeys);
  LearningSpec spec;
  spec.rule = ParseLearningRule(learning.Choice("rule", LearningRuleNames(), ToString(spec.rule)));
  spec.eigenvalue = learning.Double("eigenvalue", spec.eigenvalue);
  spec.initial_input = learning.Choice("initial_input", kInitialInputs, "zero") == "zero"
                           ? InitialInput::kZero
                           : InitialInput::kDesired;
  spec.output = ParseOutputKind(learning.Choice("output", kOutputs, ToString(spec.output)));
  spec.refuse_unstable = learning.Bool("refuse_unstable", spec.refuse_unstable);
  const std::string require = learning.Choice("require", kRequirements, "none");
  spec.require = require == "monotonic"    ? LearningRequirement::kMonotonic
                 : require == "asymptotic" ? LearningRequirement::kAsymptotic
                                           : LearningRequirement::kNone;
  return spec;
}

ProtocolSpec ReadProtocol(const MapView& top) {
  ProtocolSpec spec;
  const std::optional<YAML::Node> node = top.Get(kProtocolKey);
  if (!node) return spec;
  const MapView protocol(*node, kProtocolKey, top.reporter());
  protocol.RequireKnownKeys(kProtocolKeys);
  spec.mode = ParseProtocolMode(
      protocol.Choice(kProtocolModeKey, ProtocolModeNames(), ToString(spec.mode)));
  spec.time_scale = protocol.Double(kTimeScaleKey, spec.time_scale);
  const std::string time_scale = Child(kProtocolKey, kTimeScaleKey);
  if (!(spec.time_scale >= 0.0) || !std::isfinite(spec.time_scale)) {
    top.reporter().Fail(time_scale,
                        "must be a finite number >= 0 (got " + FormatNumber(spec.time_scale, 12) +
                            "); 1 runs at real speed, 0.1 ten times faster");
  }
  if (spec.mode == ProtocolMode::kRealtime && spec.time_scale == 0.0) {
    top.reporter().Fail(time_scale,
                        "0 means no clock, but realtime steps on one; set time_scale > 0 (1 is "
                        "real speed), or mode=batch to play as fast as the plant can");
  }
  return spec;
}

RunLimits ReadLimits(const MapView& top) {
  RunLimits limits;
  const std::optional<YAML::Node> node = top.Get("limits");
  if (!node) return limits;
  const MapView map(*node, "limits", top.reporter());
  map.RequireKnownKeys(kLimitsKeys);
  for (auto [key, value] : {std::pair<const char*, double*>{"max_error", &limits.max_error},
                            std::pair<const char*, double*>{"max_input", &limits.max_input}}) {
    *value = map.Double(key, *value);
    if (!(*value >= 0.0) || !std::isfinite(*value)) {
      top.reporter().Fail(std::string("limits.") + key,
                          "must be a finite number >= 0 (got " + FormatNumber(*value, 12) +
                              "); 0 is no limit");
    }
  }
  return limits;
}

std::vector<int> DefaultPlotRepetitions(int repetitions) {
  return PlotRepetitionsWithin({1, 2, 3, 5, 10, repetitions}, repetitions);
}

std::vector<int> PlotRepetitionsWithin(std::vector<int> chosen, int repetitions) {
  chosen.erase(
      std::remove_if(chosen.begin(), chosen.end(), [&](int rep) { return rep > repetitions; }),
      chosen.end());
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  return chosen;
}

std::vector<int> PlotRepetitionsOfRun(std::vector<int> chosen, int planned, int run) {
  if (run >= planned) return chosen;
  std::replace(chosen.begin(), chosen.end(), planned, run);
  return PlotRepetitionsWithin(std::move(chosen), run);
}

/// Repetition numbers, or `last` for the final one; default [1, 2, 3, 5, 10, last]. Numbers
/// beyond the run's repetitions are skipped, so `--set repetitions=5` works with any list.
std::vector<int> ReadPlotRepetitions(const MapView* plots, int repetitions,
                                     const Reporter& reporter) {
  std::optional<YAML::Node> list = plots ? plots->Get("repetitions") : std::nullopt;
  if (!list) return DefaultPlotRepetitions(repetitions);
  const std::string key = "plots.repetitions";
  if (!list->IsSequence()) {
    reporter.Fail(key,
                  "expected a list of repetition numbers, e.g. [1, 2, 3, 5, 10, last]; got " +
                      Describe(*list));
  }
  std::vector<int> chosen;
  for (size_t i = 0; i < list->size(); ++i) {
    const YAML::Node item = (*list)[i];
    const std::string item_key = key + "." + std::to_string(i);
    if (item.IsScalar() && item.Scalar() == "last") {
      chosen.push_back(repetitions);
      continue;
    }
    const int rep = plots->AsInt(item, item_key);
    if (rep < 1) {
      reporter.Fail(item_key, "repetitions count from 1 (got " + std::to_string(rep) +
                                  "); use e.g. [1, 2, 3, 5, 10, last]");
    }
    chosen.push_back(rep);
  }
  return PlotRepetitionsWithin(std::move(chosen), repetitions);
}

std::string Stem(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = name.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}

std::vector<int> ReadPlots(const MapView& top, int repetitions) {
  const std::optional<YAML::Node> node = top.Get("plots");
  if (!node) return ReadPlotRepetitions(nullptr, repetitions, top.reporter());
  const MapView plots(*node, "plots", top.reporter());
  plots.RequireKnownKeys(kPlotsKeys);
  return ReadPlotRepetitions(&plots, repetitions, top.reporter());
}

PlotFormat ReadPlotFormat(const MapView& top) {
  const std::optional<YAML::Node> node = top.Get("plots");
  if (!node) return PlotFormat::kSvg;
  const MapView plots(*node, "plots", top.reporter());
  return ParsePlotFormat(plots.Choice("format", PlotFormatNames(), ToString(PlotFormat::kSvg)));
}

void ReadSampling(const MapView& top, double& sample_time, double& duration) {
  sample_time = top.Double("sample_time", sample_time);
  if (!(sample_time > 0.0)) {
    top.reporter().Fail("sample_time", "must be > 0 (got " + FormatNumber(sample_time, 12) +
                                     "); set e.g. sample_time=0.02");
  }
  duration = top.Double("duration", duration);
  if (!(duration > 0.0)) {
    top.reporter().Fail("duration",
                  "must be > 0 (got " + FormatNumber(duration, 12) + "); set e.g. duration=1.0");
  }
  const double ratio = duration / sample_time;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * std::max(1.0, ratio) || ratio < 0.5) {
    top.reporter().Fail("sample_time", "duration " + FormatNumber(duration, 12) +
                                     " s is not a whole number of samples of " +
                                     FormatNumber(sample_time, 12) + " s (" + FormatNumber(ratio, 12) +
                                     "); choose sample_time = duration / p for an integer p >= 1");
  }
}

void ReadRunKeys(const MapView& top, int& repetitions, double& sample_time, double& duration,
                 double& tolerance) {
  repetitions = top.Int("repetitions", repetitions);
  if (repetitions < 1) {
    top.reporter().Fail("repetitions", "must be >= 1 (got " + std::to_string(repetitions) +
                                     "); set e.g. repetitions=51");
  }
  ReadSampling(top, sample_time, duration);
  tolerance = top.Double("tolerance", tolerance);
  if (tolerance < 0.0) {
    top.reporter().Fail("tolerance",
                  "must be >= 0 (got " + FormatNumber(tolerance, 12) + "); 0 runs every repetition");
  }

}

YAML::Node LoadYamlMap(const std::string& path, const std::string& kind,
                       const std::string& example_keys) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ScenarioError(path + ": cannot open the " + kind + " file; check the path");
  } catch (const YAML::Exception& e) {
    throw ScenarioError(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                        std::to_string(e.mark.column + 1) + ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) {
    throw ScenarioError(path + ": a " + kind + " is a YAML map of keys " + example_keys +
                        ", got " + Describe(root));
  }
  return root;
}

}  // namespace dlc
