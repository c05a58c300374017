#include "dlc/study/chain_scenario.h"

#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "dlc/common/text_format.h"

namespace dlc {
namespace {

// Poles cycled through along the chain, so that neighbours differ, each with C = (1 - pole)^order
// (unit steady-state gain); literals, so that the file shows short exact numbers.
struct FirstOrder {
  double pole, c;
};
constexpr FirstOrder kFirstOrder[] = {
    {0.85, 0.15}, {0.875, 0.125}, {0.9, 0.1}, {0.925, 0.075}, {0.95, 0.05}};
// A double pole r (0.5, 0.4, 0.6): A = [[2r, -r^2], [1, 0]], B = [1, 0]', C = [(1 - r)^2, 0].
// Fast on purpose: with r = 0.8 the learning's error grows several times above the first
// repetition's before it decays (the lifted E is far from normal), and a chain of many such
// axes takes a hundred repetitions to settle.
struct SecondOrder {
  double two_r, minus_r_squared, c;
};
constexpr SecondOrder kSecondOrder[] = {{1.0, -0.25, 0.25}, {0.8, -0.16, 0.36}, {1.2, -0.36, 0.16}};

// limits of the generated chain (see ChainScenario).
constexpr double kMaxError = 1000.0;
constexpr double kMaxInput = 1e6;

// A number written as the shortest text that reads back as exactly that double.
YAML::Node Number(double value) { return YAML::Node(FormatShortest(value)); }

YAML::Node Row(const std::vector<double>& values) {
  YAML::Node row(YAML::NodeType::Sequence);
  for (double value : values) row.push_back(Number(value));
  row.SetStyle(YAML::EmitterStyle::Flow);
  return row;
}

YAML::Node Matrix(const std::vector<std::vector<double>>& rows) {
  YAML::Node matrix(YAML::NodeType::Sequence);
  for (const std::vector<double>& row : rows) matrix.push_back(Row(row));
  matrix.SetStyle(YAML::EmitterStyle::Flow);
  return matrix;
}

bool IsSecondOrder(ChainOrder order, int axis) {
  return order == ChainOrder::kSecond || (order == ChainOrder::kMixed && axis % 2 == 1);
}

void Require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument(message);
}

}  // namespace

ChainOrder ParseChainOrder(const std::string& name) {
  if (name == "first") return ChainOrder::kFirst;
  if (name == "second") return ChainOrder::kSecond;
  if (name == "mixed") return ChainOrder::kMixed;
  throw std::invalid_argument("--order: unknown order '" + name + "'; use first, second or mixed");
}

std::string ToString(ChainOrder order) {
  switch (order) {
    case ChainOrder::kFirst: return "first";
    case ChainOrder::kSecond: return "second";
    case ChainOrder::kMixed: return "mixed";
  }
  return "?";
}

YAML::Node ChainScenario(const ChainScenarioOptions& options) {
  const int n = options.axes;
  Require(n >= 1, "--axes: must be >= 1 (got " + std::to_string(n) + ")");
  Require(std::isfinite(options.coupling) && std::fabs(options.coupling) < 1,
          "--coupling: must be in (-1, 1) (got " + FormatNumber(options.coupling) +
              "): each link's steady-state gain, compounded along the chain; for a stronger "
              "coupling edit plant.coupling of the generated file");
  Require(options.repetitions >= 1,
          "--repetitions: must be >= 1 (got " + std::to_string(options.repetitions) + ")");
  Require(std::isfinite(options.eigenvalue) && std::fabs(options.eigenvalue) < 1,
          "--eigenvalue: must be in (-1, 1) (got " + FormatNumber(options.eigenvalue) +
              "): the lifted spectral radius, below 1 for convergence");

  YAML::Node subsystems(YAML::NodeType::Sequence);
  std::vector<int> first_state(n);  // index of axis i's first state in the plant's state
  std::vector<double> output_weight(n);  // C_i's first entry: y_i = weight * first state
  int states = 0;
  for (int i = 0; i < n; ++i) {
    YAML::Node subsystem(YAML::NodeType::Map);
    first_state[i] = states;
    if (IsSecondOrder(options.order, i)) {
      const SecondOrder& s = kSecondOrder[(i / 2) % std::size(kSecondOrder)];
      subsystem["A"] = Matrix({{s.two_r, s.minus_r_squared}, {1.0, 0.0}});
      subsystem["B"] = Matrix({{1.0}, {0.0}});
      subsystem["C"] = Matrix({{s.c, 0.0}});
      output_weight[i] = s.c;
      states += 2;
    } else {
      const FirstOrder& f = kFirstOrder[i % std::size(kFirstOrder)];
      subsystem["A"] = Matrix({{f.pole}});
      subsystem["B"] = Matrix({{1.0}});
      subsystem["C"] = Matrix({{f.c}});
      output_weight[i] = f.c;
      states += 1;
    }
    subsystem.SetStyle(YAML::EmitterStyle::Flow);
    subsystems.push_back(subsystem);
  }
  // x_i,first(k+1) += coupling * y_{i+1}(k): the entry is C_{i+1}'s weight of its first state.
  std::vector<std::vector<double>> coupling_matrix(states, std::vector<double>(states, 0.0));
  for (int i = 0; i + 1 < n; ++i) {
    coupling_matrix[first_state[i]][first_state[i + 1]] = output_weight[i + 1];
  }

  YAML::Node plant(YAML::NodeType::Map);
  plant["type"] = "coupled_lti";
  plant["subsystems"] = subsystems;
  plant["coupling"] = Number(options.coupling);
  YAML::Node matrix(YAML::NodeType::Sequence);
  for (const std::vector<double>& row : coupling_matrix) matrix.push_back(Row(row));
  plant["coupling_matrix"] = matrix;

  YAML::Node axes(YAML::NodeType::Sequence);
  for (int i = 0; i < n; ++i) {
    YAML::Node axis(YAML::NodeType::Map);
    axis["trajectory"] = i % 2 == 0 ? "s1" : "s2";
    if (i % 4 >= 2) axis["scale"] = Number(0.5);
    axis.SetStyle(YAML::EmitterStyle::Flow);
    axes.push_back(axis);
  }

  YAML::Node learning(YAML::NodeType::Map);
  learning["rule"] = "alternating";
  learning["eigenvalue"] = Number(options.eigenvalue);
  learning["initial_input"] = "desired";
  learning["output"] = "position";

  YAML::Node scenario(YAML::NodeType::Map);
  scenario["name"] = "chain_" + std::to_string(n) + "_axes";
  scenario["repetitions"] = options.repetitions;
  scenario["sample_time"] = Number(0.02);
  scenario["duration"] = Number(1.0);
  scenario["plant"] = plant;
  scenario["axes"] = axes;
  scenario["learning"] = learning;
  // Where a runaway run stops (exit 1) instead of overflowing: a thousand times the
  // trajectories' amplitude (1), far above this chain's converging runs (max|e| below 10).
  YAML::Node limits(YAML::NodeType::Map);
  limits["max_error"] = Number(kMaxError);
  limits["max_input"] = Number(kMaxInput);
  limits.SetStyle(YAML::EmitterStyle::Flow);
  scenario["limits"] = limits;
  YAML::Node plots(YAML::NodeType::Map);
  plots["repetitions"] = Row({1, 2, 5, 10});
  plots["repetitions"].push_back("last");
  scenario["plots"] = plots;
  return scenario;
}

std::string ChainScenarioText(const ChainScenarioOptions& options) {
  const YAML::Node scenario = ChainScenario(options);
  YAML::Emitter out;
  out << YAML::Comment("Generated by: dlc scenario chain --axes " + std::to_string(options.axes) +
                       " --coupling " + FormatShortest(options.coupling) + " --order " +
                       ToString(options.order) + " --repetitions " +
                       std::to_string(options.repetitions) + " --eigenvalue " +
                       FormatShortest(options.eigenvalue))
      << YAML::Newline
      << YAML::Comment("Axis i+1's output drives axis i's first state (steady-state gain "
                       "coupling per link); the learning converges for any N (dlc analyze: "
                       "spectral radius = |eigenvalue|).")
      << YAML::Newline << scenario;
  if (!out.good()) throw std::runtime_error("cannot write the chain scenario: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

}  // namespace dlc
