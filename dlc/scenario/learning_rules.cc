#include "dlc/scenario/learning_rules.h"

#include <algorithm>
#include <stdexcept>

#include "dlc/common/text_format.h"

namespace dlc {
namespace {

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

}  // namespace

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
