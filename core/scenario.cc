#include "core/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/scenario_overrides.h"
#include "core/scenario_schema.h"
#include "core/text_format.h"
#include "core/yaml_view.h"

namespace dlc {
namespace {

const std::vector<std::string> kPlantTypes = {"coupled_lti", "polar_robot"};
const std::vector<std::string> kRobotModels = {"nonlinear", "linearized"};
const std::vector<std::string> kRules = {"integral", "alternating", "alternating_eigenvalue",
                                         "matrix"};
const std::vector<std::string> kInitialInputs = {"zero", "desired"};
const std::vector<std::string> kOutputs = {"position", "velocity"};
const std::vector<std::string> kShapes = {"s1", "s2"};

// ---------------------------------------------------------------------------------------------
// Validation into the Scenario struct.

void ReadCoupledLti(const MapView& plant, CoupledLtiSpec& lti) {
  const Reporter& reporter = plant.reporter();
  const std::string example = "[{A: 0.905, B: 1, C: 0.099}]";
  int state_dimension = 0;
  int index = 0;
  for (const YAML::Node& item : ListItems(plant.Require("subsystems", "subsystems: " + example),
                                          plant.key("subsystems"), reporter, example)) {
    const MapView view(item, plant.key("subsystems") + "." + std::to_string(index++), reporter);
    view.RequireKnownKeys(kSubsystemKeys);
    LtiSubsystem subsystem;
    subsystem.A =
        view.Matrix(view.Require("A", "A: [[0.905]]"), view.key("A"), MapView::Flat::kReject);
    subsystem.B =
        view.Matrix(view.Require("B", "B: [[1.0]]"), view.key("B"), MapView::Flat::kColumn);
    subsystem.C =
        view.Matrix(view.Require("C", "C: [[0.099]]"), view.key("C"), MapView::Flat::kRow);
    const int n = static_cast<int>(subsystem.A.rows());
    if (subsystem.A.cols() != n) {
      reporter.Fail(view.key("A"), "must be square, got " + std::to_string(n) + "x" +
                                       std::to_string(subsystem.A.cols()));
    }
    if (subsystem.B.rows() != n || subsystem.B.cols() != 1) {
      reporter.Fail(view.key("B"), "must be " + std::to_string(n) +
                                       "x1 (one input, as many rows as A), got " +
                                       std::to_string(subsystem.B.rows()) + "x" +
                                       std::to_string(subsystem.B.cols()));
    }
    if (subsystem.C.rows() != 1 || subsystem.C.cols() != n) {
      reporter.Fail(view.key("C"), "must be 1x" + std::to_string(n) +
                                       " (one output, as many columns as A), got " +
                                       std::to_string(subsystem.C.rows()) + "x" +
                                       std::to_string(subsystem.C.cols()));
    }
    state_dimension += n;
    lti.subsystems.push_back(std::move(subsystem));
  }

  lti.coupling = plant.Double("coupling", 0.0);
  const std::string dims = std::to_string(state_dimension) + "x" + std::to_string(state_dimension);
  if (std::optional<YAML::Node> node = plant.Get("coupling_matrix")) {
    lti.coupling_matrix = plant.Matrix(*node, plant.key("coupling_matrix"), MapView::Flat::kReject);
    if (lti.coupling_matrix.rows() != state_dimension ||
        lti.coupling_matrix.cols() != state_dimension) {
      plant.reporter().Fail(plant.key("coupling_matrix"),
                            "must be " + dims + " (the total state dimension), got " +
                                std::to_string(lti.coupling_matrix.rows()) + "x" +
                                std::to_string(lti.coupling_matrix.cols()));
    }
  } else if (lti.coupling != 0.0) {
    plant.reporter().Fail(plant.key("coupling_matrix"),
                          "missing but coupling is " + FormatNumber(lti.coupling, 12) + "; give the " + dims +
                              " matrix the coupling multiplies");
  } else {
    lti.coupling_matrix = Eigen::MatrixXd::Zero(state_dimension, state_dimension);
  }
}

void ReadPolarRobot(const MapView& plant, PolarRobotSpec& robot) {
  robot.model = plant.Choice("model", kRobotModels, "nonlinear") == "nonlinear"
                    ? PolarRobotSpec::Model::kNonlinear
                    : PolarRobotSpec::Model::kLinearized;
  auto positive = [&](const std::string& name, double fallback) {
    const double value = plant.Double(name, fallback);
    if (!(value > 0.0)) {
      plant.reporter().Fail(plant.key(name), "must be > 0 (got " + FormatNumber(value, 12) + "); set e.g. " +
                                                 name + "=" + FormatNumber(fallback, 12));
    }
    return value;
  };
  robot.mass_base = positive("mass_base", robot.mass_base);
  robot.mass_load = plant.Double("mass_load", robot.mass_load);
  if (robot.mass_load < 0.0) {
    plant.reporter().Fail(plant.key("mass_load"),
                          "must be >= 0 (got " + FormatNumber(robot.mass_load, 12) + ")");
  }
  robot.load_offset = plant.Double("load_offset", robot.load_offset);
  robot.inertia = positive("inertia", robot.inertia);
  robot.kp_r = plant.Double("kp_r", robot.kp_r);
  robot.kd_r = plant.Double("kd_r", robot.kd_r);
  robot.kp_theta = plant.Double("kp_theta", robot.kp_theta);
  robot.kd_theta = plant.Double("kd_theta", robot.kd_theta);
  robot.integration_tolerance = positive("integration_tolerance", robot.integration_tolerance);
  if (robot.integration_tolerance >= 1e-3) {
    plant.reporter().Fail(plant.key("integration_tolerance"),
                          "must be < 1e-3 for meaningful results (got " +
                              FormatNumber(robot.integration_tolerance, 12) + "); use e.g. 1e-11");
  }
}

void ReadPlant(const MapView& plant, PlantSpec& spec) {
  plant.Require("type", "type: coupled_lti (or polar_robot)");
  const std::string type = plant.Choice("type", kPlantTypes, "");
  if (type == "coupled_lti") {
    plant.RequireKnownKeys(kCoupledLtiKeys, " for type coupled_lti");
    spec.type = PlantSpec::Type::kCoupledLti;
    ReadCoupledLti(plant, spec.lti);
  } else {
    plant.RequireKnownKeys(kPolarRobotKeys, " for type polar_robot");
    spec.type = PlantSpec::Type::kPolarRobot;
    ReadPolarRobot(plant, spec.robot);
  }
}

std::string Directory(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

AxisSpec ReadAxis(const MapView& axis, const std::string& scenario_path) {
  axis.RequireKnownKeys(kAxisKeys);
  const Reporter& reporter = axis.reporter();
  AxisSpec spec;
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
    std::string csv = axis.String("trajectory_csv", "");
    if (csv.empty() || csv.front() != '/') csv = Directory(scenario_path) + csv;
    try {
      spec.trajectory = Trajectory::FromCsv(csv);
    } catch (const std::exception& e) {
      reporter.Fail(axis.key("trajectory_csv"), e.what());
    }
  }
  spec.input_influence = axis.OptionalDouble("input_influence");
  if (spec.input_influence && *spec.input_influence == 0.0) {
    reporter.Fail(axis.key("input_influence"),
                  "must be non-zero: the gain is (1 - eigenvalue) / input_influence");
  }
  spec.gain = axis.OptionalDouble("gain");
  if (std::optional<YAML::Node> node = axis.Get("learning_matrix")) {
    spec.learning_matrix = axis.Matrix(*node, axis.key("learning_matrix"), MapView::Flat::kReject);
  }
  if (std::optional<YAML::Node> node = axis.Get("learning_column")) {
    spec.learning_column = axis.Vector(*node, axis.key("learning_column"));
  }
  return spec;
}

/// The matrix rule needs, per axis, exactly one of a p×p lower-triangular L_i or its first column.
void CheckLearningMatrices(const Scenario& scenario, const Reporter& reporter) {
  const int p = scenario.steps();
  for (int i = 0; i < scenario.num_axes(); ++i) {
    const AxisSpec& axis = scenario.axes[i];
    const std::string key = "axes." + std::to_string(i);
    if (axis.learning_matrix.has_value() == axis.learning_column.has_value()) {
      reporter.Fail(key, axis.learning_matrix ? "give learning_matrix or learning_column, not both"
                                              : "learning.rule matrix needs learning_matrix (" +
                                                    std::to_string(p) + "x" + std::to_string(p) +
                                                    ", lower-triangular) or learning_column (" +
                                                    std::to_string(p) + " numbers)");
    }
    if (axis.learning_matrix) {
      const Eigen::MatrixXd& L = *axis.learning_matrix;
      if (L.rows() != p || L.cols() != p) {
        reporter.Fail(key + ".learning_matrix",
                      "must be " + std::to_string(p) + "x" + std::to_string(p) +
                          " (p = duration / sample_time), got " + std::to_string(L.rows()) + "x" +
                          std::to_string(L.cols()));
      }
      const Eigen::MatrixXd upper = L.triangularView<Eigen::StrictlyUpper>();
      Eigen::Index row = 0, col = 0;
      if (upper.cwiseAbs().maxCoeff(&row, &col) > 0.0) {
        reporter.Fail(key + ".learning_matrix",
                      "must be lower-triangular (a causal update), but entry (" +
                          std::to_string(row) + ", " + std::to_string(col) + ") is " +
                          FormatNumber(L(row, col), 12) + "; set the entries above the diagonal to 0");
      }
    }
    if (axis.learning_column && axis.learning_column->size() != p) {
      reporter.Fail(key + ".learning_column", "must have " + std::to_string(p) +
                                                  " numbers (p = duration / sample_time), got " +
                                                  std::to_string(axis.learning_column->size()));
    }
  }
}

LearningSpec ReadLearning(const MapView& learning) {
  learning.RequireKnownKeys(kLearningKeys);
  LearningSpec spec;
  spec.rule = ParseLearningRule(learning.Choice("rule", kRules, ToString(spec.rule)));
  spec.eigenvalue = learning.Double("eigenvalue", spec.eigenvalue);
  spec.initial_input = learning.Choice("initial_input", kInitialInputs, "zero") == "zero"
                           ? InitialInput::kZero
                           : InitialInput::kDesired;
  spec.output = ParseOutputKind(learning.Choice("output", kOutputs, ToString(spec.output)));
  spec.refuse_unstable = learning.Bool("refuse_unstable", spec.refuse_unstable);
  return spec;
}

/// Repetition numbers, or `last` for the final one; default [1, 2, 3, 5, 10, last]. Numbers
/// beyond the run's repetitions are skipped, so `--set repetitions=5` works with any list.
std::vector<int> ReadPlotRepetitions(const MapView* plots, int repetitions,
                                     const Reporter& reporter) {
  std::vector<int> chosen;
  std::optional<YAML::Node> list = plots ? plots->Get("repetitions") : std::nullopt;
  if (!list) {
    chosen = {1, 2, 3, 5, 10, repetitions};
  } else {
    const std::string key = "plots.repetitions";
    if (!list->IsSequence()) {
      reporter.Fail(key,
                    "expected a list of repetition numbers, e.g. [1, 2, 3, 5, 10, last]; "
                    "got " +
                        Describe(*list));
    }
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
  }
  chosen.erase(
      std::remove_if(chosen.begin(), chosen.end(), [&](int rep) { return rep > repetitions; }),
      chosen.end());
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  return chosen;
}

std::string Stem(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = name.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}

Scenario ReadScenario(const YAML::Node& root, const std::string& path, const Reporter& reporter) {
  const MapView top(root, "", reporter);
  top.RequireKnownKeys(kTopKeys);
  Scenario scenario;
  scenario.source = path;
  scenario.name = top.String("name", Stem(path));

  scenario.repetitions = top.Int("repetitions", scenario.repetitions);
  if (scenario.repetitions < 1) {
    reporter.Fail("repetitions", "must be >= 1 (got " + std::to_string(scenario.repetitions) +
                                     "); set e.g. repetitions=51");
  }
  scenario.sample_time = top.Double("sample_time", scenario.sample_time);
  if (!(scenario.sample_time > 0.0)) {
    reporter.Fail("sample_time", "must be > 0 (got " + FormatNumber(scenario.sample_time, 12) +
                                     "); set e.g. sample_time=0.02");
  }
  scenario.duration = top.Double("duration", scenario.duration);
  if (!(scenario.duration > 0.0)) {
    reporter.Fail("duration",
                  "must be > 0 (got " + FormatNumber(scenario.duration, 12) + "); set e.g. duration=1.0");
  }
  const double ratio = scenario.duration / scenario.sample_time;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * std::max(1.0, ratio) || ratio < 0.5) {
    reporter.Fail("sample_time", "duration " + FormatNumber(scenario.duration, 12) +
                                     " s is not a whole number of samples of " +
                                     FormatNumber(scenario.sample_time, 12) + " s (" + FormatNumber(ratio, 12) +
                                     "); choose sample_time = duration / p for an integer p >= 1");
  }
  scenario.tolerance = top.Double("tolerance", scenario.tolerance);
  if (scenario.tolerance < 0.0) {
    reporter.Fail("tolerance",
                  "must be >= 0 (got " + FormatNumber(scenario.tolerance, 12) + "); 0 runs every repetition");
  }

  ReadPlant(MapView(top.Require("plant", "plant: {type: coupled_lti, ...}"), "plant", reporter),
            scenario.plant);

  const std::string axes_example = "[{trajectory: s1}, {trajectory: s2}]";
  int index = 0;
  for (const YAML::Node& item :
       ListItems(top.Require("axes", "axes: " + axes_example), "axes", reporter, axes_example)) {
    scenario.axes.push_back(
        ReadAxis(MapView(item, "axes." + std::to_string(index++), reporter), path));
  }
  const int plant_axes = scenario.plant.type == PlantSpec::Type::kCoupledLti
                             ? static_cast<int>(scenario.plant.lti.subsystems.size())
                             : 2;
  if (scenario.num_axes() != plant_axes) {
    reporter.Fail("axes", "has " + std::to_string(scenario.num_axes()) + " items but the plant " +
                              (scenario.plant.type == PlantSpec::Type::kCoupledLti
                                   ? "has " + std::to_string(plant_axes) + " subsystems"
                                   : std::string("polar_robot has 2 joints (r, theta)")) +
                              "; give one axis per plant input");
  }

  if (std::optional<YAML::Node> learning = top.Get("learning")) {
    scenario.learning = ReadLearning(MapView(*learning, "learning", reporter));
  }
  if (scenario.learning.output == OutputKind::kVelocity &&
      scenario.plant.type == PlantSpec::Type::kCoupledLti) {
    reporter.Fail("learning.output",
                  "velocity needs a plant that measures velocities (polar_robot); the "
                  "coupled_lti plant has position outputs only; use learning.output=position");
  }
  if (scenario.learning.rule == LearningRule::kMatrix) CheckLearningMatrices(scenario, reporter);

  if (std::optional<YAML::Node> plots_node = top.Get("plots")) {
    const MapView plots(*plots_node, "plots", reporter);
    plots.RequireKnownKeys(kPlotsKeys);
    scenario.plot_repetitions = ReadPlotRepetitions(&plots, scenario.repetitions, reporter);
  } else {
    scenario.plot_repetitions = ReadPlotRepetitions(nullptr, scenario.repetitions, reporter);
  }
  return scenario;
}

}  // namespace

LearningRule ParseLearningRule(const std::string& name) {
  if (name == "integral") return LearningRule::kIntegral;
  if (name == "alternating") return LearningRule::kAlternating;
  if (name == "alternating_eigenvalue") return LearningRule::kAlternatingEigenvalue;
  if (name == "matrix") return LearningRule::kMatrix;
  throw std::invalid_argument("unknown learning rule '" + name + "': use one of " + Join(kRules));
}

std::string ToString(LearningRule rule) {
  switch (rule) {
    case LearningRule::kIntegral:
      return "integral";
    case LearningRule::kAlternating:
      return "alternating";
    case LearningRule::kAlternatingEigenvalue:
      return "alternating_eigenvalue";
    case LearningRule::kMatrix:
      return "matrix";
  }
  return "unknown";
}

int Scenario::steps() const { return static_cast<int>(std::lround(duration / sample_time)); }

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  const Reporter reporter(path);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ScenarioError(path + ": cannot open the scenario file; check the path");
  } catch (const YAML::Exception& e) {
    throw ScenarioError(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                        std::to_string(e.mark.column + 1) + ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) {
    throw ScenarioError(path + ": a scenario is a YAML map of keys (name, plant, axes, ...), got " +
                        Describe(root));
  }
  for (const std::string& assignment : overrides) ApplyOverride(root, assignment, reporter);
  try {
    return ReadScenario(root, path, reporter);
  } catch (const YAML::Exception& e) {
    // yaml-cpp should not throw past the checks above; if it does, keep the one-line contract.
    throw ScenarioError(path + ": " + e.msg);
  }
}

}  // namespace dlc
