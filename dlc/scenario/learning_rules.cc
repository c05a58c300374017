#include "dlc/scenario/learning_rules.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "dlc/common/text_format.h"

namespace dlc {
namespace {

/// The matrix rule needs, per axis, exactly one of a p×p lower-triangular L_i or its first column.
void CheckLearningMatrices(const Scenario& scenario, int i, const Reporter& reporter) {
  const int p = scenario.steps();
  {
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

std::string AxisKey(int axis, const std::string& field) {
  return "axes." + std::to_string(axis) + "." + field;
}

/// Phase lead needs m < p.
void CheckLead(const Scenario& scenario, int i, const Reporter& reporter) {
  const int p = scenario.steps();
  const int lead = scenario.axes[i].lead.value_or(0);
  if (lead >= p) {
    reporter.Fail(AxisKey(i, "lead"), "must be a whole number of samples in 0.." +
                                          std::to_string(p - 1) + " (p = " + std::to_string(p) +
                                          "), got " + std::to_string(lead));
  }
}

/// Norm-optimal needs p within its dense limit, and P_i (when given) of size p, once.
void CheckNormOptimal(const Scenario& scenario, int i, const Reporter& reporter) {
  const int p = scenario.steps();
  const AxisSpec& axis = scenario.axes[i];
  const std::string size = std::to_string(p) + "x" + std::to_string(p);
  if (p > kNormOptimalStepsMax) reporter.Fail(AxisKey(i, "rule"), NormOptimalSizeProblem(p));
  if (axis.lifted_plant && axis.impulse_response) {
    reporter.Fail(AxisKey(i, "lifted_plant"), "give lifted_plant or impulse_response, not both");
  }
  if (axis.lifted_plant && (axis.lifted_plant->rows() != p || axis.lifted_plant->cols() != p)) {
    reporter.Fail(AxisKey(i, "lifted_plant"),
                  "must be " + size + " (p = duration / sample_time), got " +
                      std::to_string(axis.lifted_plant->rows()) + "x" +
                      std::to_string(axis.lifted_plant->cols()));
  }
  if (axis.impulse_response && axis.impulse_response->size() != p) {
    reporter.Fail(AxisKey(i, "impulse_response"),
                  "must have " + std::to_string(p) + " numbers (p = duration / sample_time), got " +
                      std::to_string(axis.impulse_response->size()));
  }
}

}  // namespace

std::string NormOptimalSizeProblem(int steps) {
  const double megabytes = 2.0 * 8.0 * static_cast<double>(steps) * steps / 1e6;
  return "norm_optimal builds a dense p x p L_i: p = " + std::to_string(steps) + " would need " +
         FormatNumber(megabytes, 4) + " MB and an O(p^3) solve; it is limited to p <= " +
         std::to_string(kNormOptimalStepsMax) + " (fewer samples: raise sample_time or "
         "shorten duration), or choose another rule";
}

void CheckKeysOfAxisRule(const AxisSpec& axis, LearningRule rule, const std::string& prefix,
                         const Reporter& reporter) {
  const std::vector<std::pair<const char*, bool>> given = {
      {"derivative_gain", axis.derivative_gain.has_value()},
      {"lead", axis.lead.has_value()},
      {"weight_q", axis.weight_q.has_value()},
      {"weight_r", axis.weight_r.has_value()},
      {"impulse_response", axis.impulse_response.has_value()},
      {"lifted_plant", axis.lifted_plant.has_value()}};
  const std::vector<std::string>& reads = LearningRuleOf(rule).axis_keys;
  for (const auto& [key, has] : given) {
    if (!has || std::find(reads.begin(), reads.end(), key) != reads.end()) continue;
    std::string readers;
    for (const LearningRuleDescriptor& other : LearningRules()) {
      if (std::find(other.axis_keys.begin(), other.axis_keys.end(), key) !=
          other.axis_keys.end()) {
        readers += (readers.empty() ? "" : " or ") + other.name;
      }
    }
    reporter.Fail(prefix + "." + key, "is read only by rule " + readers + ", but this axis learns "
                                      "by " + LearningRuleOf(rule).name + "; remove it, or set " +
                                      prefix + ".rule=" + readers.substr(0, readers.find(' ')));
  }
}

void CheckAxisRules(const Scenario& scenario, const Reporter& reporter) {
  for (int i = 0; i < scenario.num_axes(); ++i) {
    const LearningRule rule = AxisRule(scenario.learning, scenario.axes[i]);
    CheckKeysOfAxisRule(scenario.axes[i], rule, "axes." + std::to_string(i), reporter);
    if (const auto check = LearningRuleOf(rule).check) check(scenario, i, reporter);
  }
}

const std::vector<LearningRuleDescriptor>& LearningRules() {
  // A new rule is one line here, one LearningRule value, and one law in
  // dlc/learning/learning_law.cc (learning_law_test fails until it exists).
  static const std::vector<LearningRuleDescriptor> rules = {
      {LearningRule::kIntegral, "integral", {"input_influence", "gain"}, nullptr},
      {LearningRule::kAlternating, "alternating", {"input_influence", "gain"}, nullptr},
      {LearningRule::kAlternatingEigenvalue,
       "alternating_eigenvalue",
       {"input_influence", "gain"},
       nullptr},
      {LearningRule::kMatrix,
       "matrix",
       {"learning_matrix", "learning_column"},
       CheckLearningMatrices},
      {LearningRule::kPd, "pd", {"input_influence", "gain", "derivative_gain"}, nullptr},
      {LearningRule::kLead, "lead", {"input_influence", "gain", "lead"}, CheckLead},
      {LearningRule::kNormOptimal,
       "norm_optimal",
       {"weight_q", "weight_r", "impulse_response", "lifted_plant"},
       CheckNormOptimal},
  };
  return rules;
}

std::vector<std::string> LearningRuleNames() {
  std::vector<std::string> names;
  for (const LearningRuleDescriptor& rule : LearningRules()) names.push_back(rule.name);
  return names;
}

const LearningRuleDescriptor& LearningRuleOf(LearningRule rule) {
  for (const LearningRuleDescriptor& descriptor : LearningRules()) {
    if (descriptor.rule == rule) return descriptor;
  }
  throw std::logic_error("LearningRuleOf: LearningRule " + std::to_string(static_cast<int>(rule)) +
                         " has no descriptor in dlc/scenario/learning_rules.cc");
}

bool NeedsInputInfluence(LearningRule rule) {
  const std::vector<std::string>& keys = LearningRuleOf(rule).axis_keys;
  return std::find(keys.begin(), keys.end(), "input_influence") != keys.end();
}

LearningRule ParseLearningRule(const std::string& name) {
  for (const LearningRuleDescriptor& rule : LearningRules()) {
    if (rule.name == name) return rule.rule;
  }
  throw std::invalid_argument("unknown learning rule '" + name + "': use one of " +
                              Join(LearningRuleNames()));
}

std::string ToString(LearningRule rule) {
  for (const LearningRuleDescriptor& descriptor : LearningRules()) {
    if (descriptor.rule == rule) return descriptor.name;
  }
  return "unknown";
}

}  // namespace dlc
