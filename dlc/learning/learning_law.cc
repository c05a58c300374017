#include "dlc/learning/learning_law.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "dlc/scenario/learning_rules.h"
#include "dlc/common/text_format.h"

namespace dlc {
namespace {

void RequirePositiveSteps(int steps) {
  if (steps <= 0) {
    throw std::invalid_argument("learning law: steps must be > 0 (got " + std::to_string(steps) +
                                ")");
  }
}

void RequireFinite(double value, const char* what) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string("learning law: ") + what + " must be finite");
  }
}

// Lower-triangular Toeplitz matrix whose first column is `column`: L(k, l) = column(k − l).
Eigen::MatrixXd LowerToeplitz(const Eigen::VectorXd& column) {
  const Eigen::Index p = column.size();
  Eigen::MatrixXd matrix = Eigen::MatrixXd::Zero(p, p);
  for (Eigen::Index l = 0; l < p; ++l) matrix.col(l).tail(p - l) = column.head(p - l);
  return matrix;
}

std::string Key(int axis, const std::string& field) {
  return "axes." + std::to_string(axis) + "." + field;
}


// C_i B_i for the eigenvalue-based rules: given, or implied by a direct gain φ = (1 − λ)/(C_i B_i).
// `prefix` is the key prefix that error messages name ("axes.0." or "").
double InputInfluence(const LearningSpec& learning, const AxisSpec& axis,
                      const std::string& prefix) {
  if (axis.gain) {
    if (*axis.gain == 0.0 || !std::isfinite(*axis.gain) || learning.eigenvalue == 1.0) {
      throw ScenarioError(prefix + "gain: must be finite and non-zero with eigenvalue != 1 for "
                          "rule alternating_eigenvalue (it implies C_i B_i = (1 - eigenvalue) / "
                          "gain); give " + prefix + "input_influence instead");
    }
    return (1.0 - learning.eigenvalue) / *axis.gain;
  }
  if (!axis.input_influence) {
    throw ScenarioError(prefix + "input_influence: not resolved; give " + prefix +
                        "input_influence or " + prefix + "gain");
  }
  const double influence = *axis.input_influence;
  if (influence == 0.0 || !std::isfinite(influence)) {
    throw ScenarioError(prefix + "input_influence: must be finite and non-zero (got " +
                        FormatNumber(influence) + "); this axis's input does not reach its output "
                        "in one step; give " + prefix + "gain, or use rule matrix with " + prefix +
                        "learning_matrix");
  }
  return influence;
}

double Gain(const LearningSpec& learning, const AxisSpec& axis, const std::string& prefix) {
  if (axis.gain) {
    if (!std::isfinite(*axis.gain)) {
      throw ScenarioError(prefix + "gain: must be finite (got " + FormatNumber(*axis.gain) + ")");
    }
    return *axis.gain;
  }
  return (1.0 - learning.eigenvalue) / InputInfluence(learning, axis, prefix);
}

// Rule `matrix`: the axis's p×p L_i or its first column, checked against p.
LearningLaw MatrixLaw(const AxisSpec& spec, int axis, int steps) {
  const std::string matrix_key = Key(axis, "learning_matrix");
  const std::string column_key = Key(axis, "learning_column");
  const std::string p = std::to_string(steps);
  if (spec.learning_matrix && spec.learning_column) {
    throw ScenarioError(matrix_key + ": give either " + matrix_key + " or " + column_key +
                        ", not both");
  }
  if (spec.learning_matrix) {
    const Eigen::MatrixXd& m = *spec.learning_matrix;
    if (m.rows() != steps || m.cols() != steps) {
      throw ScenarioError(matrix_key + ": expected " + p + "x" + p + " (p = " + p + "), got " +
                          std::to_string(m.rows()) + "x" + std::to_string(m.cols()));
    }
    try {
      return LearningLaw::FromMatrix(m);
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(matrix_key + ": " + e.what());
    }
  }
  if (spec.learning_column) {
    if (spec.learning_column->size() != steps) {
      throw ScenarioError(column_key + ": expected " + p + " entries (p = " + p + "), got " +
                          std::to_string(spec.learning_column->size()));
    }
    try {
      return LearningLaw::FromColumn(*spec.learning_column);
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(column_key + ": " + e.what());
    }
  }
  throw ScenarioError(matrix_key + ": rule matrix needs " + matrix_key + " (" + p + "x" + p +
                      ", lower-triangular, p = " + p + ") or " + column_key + " (" + p +
                      " entries)");
}

}  // namespace

LearningLaw LearningLaw::Integral(double gain, int steps) {
  RequirePositiveSteps(steps);
  RequireFinite(gain, "gain");
  LearningLaw law(Form::kDiagonal, steps);
  law.coefficients_ = Eigen::VectorXd::Constant(steps, gain);
  return law;
}

LearningLaw LearningLaw::Alternating(double gain, int steps) {
  RequirePositiveSteps(steps);
  RequireFinite(gain, "gain");
  LearningLaw law(Form::kAlternating, steps);
  law.gain_ = gain;
  return law;
}

LearningLaw LearningLaw::AlternatingEigenvalue(double eigenvalue, double input_influence,
                                               int steps) {
  RequirePositiveSteps(steps);
  RequireFinite(eigenvalue, "eigenvalue");
  if (input_influence == 0.0 || !std::isfinite(input_influence)) {
    throw std::invalid_argument("learning law: input_influence (C_i B_i) must be finite and "
                                "non-zero");
  }
  LearningLaw law(Form::kDiagonal, steps);
  law.coefficients_.resize(steps);
  for (int k = 0; k < steps; ++k) {
    const double lambda_k = (k % 2 == 0) ? eigenvalue : -eigenvalue;
    law.coefficients_(k) = (1.0 - lambda_k) / input_influence;
  }
  return law;
}

LearningLaw LearningLaw::FromMatrix(Eigen::MatrixXd learning_matrix) {
  const Eigen::Index rows = learning_matrix.rows(), cols = learning_matrix.cols();
  if (rows != cols || rows == 0) {
    throw std::invalid_argument("learning matrix must be square and non-empty (got " +
                                std::to_string(rows) + "x" + std::to_string(cols) + ")");
  }
  if (!learning_matrix.allFinite()) {
    throw std::invalid_argument("learning matrix has non-finite entries");
  }
  const Eigen::MatrixXd upper = learning_matrix.triangularView<Eigen::StrictlyUpper>();
  if (!upper.isZero(0.0)) {
    Eigen::Index row = 0, col = 0;
    upper.cwiseAbs().maxCoeff(&row, &col);
    throw std::invalid_argument(
        "learning matrix must be lower-triangular (causal): entry (" + std::to_string(row) + ", " +
        std::to_string(col) + ") above the diagonal is " +
        FormatNumber(learning_matrix(row, col)) + "; set it to 0");
  }
  LearningLaw law(Form::kDense, static_cast<int>(rows));
  law.dense_ = std::move(learning_matrix);
  return law;
}

LearningLaw LearningLaw::FromColumn(const Eigen::VectorXd& first_column) {
  if (first_column.size() == 0) throw std::invalid_argument("learning column must not be empty");
  if (!first_column.allFinite()) {
    throw std::invalid_argument("learning column has non-finite entries");
  }
  LearningLaw law(Form::kToeplitz, static_cast<int>(first_column.size()));
  law.coefficients_ = first_column;
  return law;
}

Eigen::VectorXd LearningLaw::Correction(const Eigen::VectorXd& error) const {
  if (error.size() != steps()) {
    throw std::invalid_argument("learning law: error has " + std::to_string(error.size()) +
                                " entries, expected p = " + std::to_string(steps()));
  }
  switch (form_) {
    case Form::kDiagonal:
      return coefficients_.cwiseProduct(error);
    case Form::kAlternating: {
      // δu(k) = φ e(k+1) − δu(k−1), δu(−1) = 0: the Toeplitz product in O(p).
      Eigen::VectorXd correction(error.size());
      double previous = 0.0;
      for (Eigen::Index k = 0; k < error.size(); ++k) {
        previous = gain_ * error(k) - previous;
        correction(k) = previous;
      }
      return correction;
    }
    case Form::kToeplitz: {
      // δu(k) = Σ_{m=0..k} c(m) e(k−m): row k of the Toeplitz L, without storing L.
      Eigen::VectorXd correction(error.size());
      for (Eigen::Index k = 0; k < error.size(); ++k) {
        correction(k) = coefficients_.head(k + 1).dot(error.head(k + 1).reverse());
      }
      return correction;
    }
    case Form::kDense:
      break;
  }
  return dense_.triangularView<Eigen::Lower>() * error;
}

Eigen::VectorXd LearningLaw::TransposedCorrection(const Eigen::VectorXd& x) const {
  if (x.size() != steps()) {
    throw std::invalid_argument("learning law: vector has " + std::to_string(x.size()) +
                                " entries, expected p = " + std::to_string(steps()));
  }
  switch (form_) {
    case Form::kDiagonal:
      return coefficients_.cwiseProduct(x);
    case Form::kAlternating: {
      // (Lᵀx)(l) = φ Σ_{k>=l} (−1)^(k−l) x(k) = φ x(l) − (Lᵀx)(l+1), from the end.
      Eigen::VectorXd product(x.size());
      double next = 0.0;
      for (Eigen::Index l = x.size() - 1; l >= 0; --l) {
        next = gain_ * x(l) - next;
        product(l) = next;
      }
      return product;
    }
    case Form::kToeplitz: {
      // (Lᵀx)(l) = Σ_{m=0..p−1−l} c(m) x(l+m): column l of L, without storing L.
      const Eigen::Index p = x.size();
      Eigen::VectorXd product(p);
      for (Eigen::Index l = 0; l < p; ++l) {
        product(l) = coefficients_.head(p - l).dot(x.tail(p - l));
      }
      return product;
    }
    case Form::kDense:
      break;
  }
  return dense_.triangularView<Eigen::Lower>().transpose() * x;
}

Eigen::VectorXd LearningLaw::diagonal() const {
  switch (form_) {
    case Form::kDiagonal:
      return coefficients_;
    case Form::kAlternating:
      return Eigen::VectorXd::Constant(steps_, gain_);
    case Form::kToeplitz:
      return Eigen::VectorXd::Constant(steps_, coefficients_(0));
    case Form::kDense:
      break;
  }
  return dense_.diagonal();
}

Eigen::MatrixXd LearningLaw::matrix() const {
  switch (form_) {
    case Form::kDiagonal:
      return coefficients_.asDiagonal();
    case Form::kAlternating: {
      Eigen::VectorXd column(steps_);
      for (int m = 0; m < steps_; ++m) column(m) = (m % 2 == 0) ? gain_ : -gain_;
      return LowerToeplitz(column);
    }
    case Form::kToeplitz:
      return LowerToeplitz(coefficients_);
    case Form::kDense:
      break;
  }
  return dense_;
}

double LearningGain(const LearningSpec& learning, const AxisSpec& axis) {
  return Gain(learning, axis, "");
}

const LearningLawFactories& BuiltinLearningLawFactories() {
  static const LearningLawFactories factories = {
      {LearningRuleOf(LearningRule::kIntegral).name,
       [](const LearningSpec& learning, const AxisSpec& spec, int axis, int steps) {
         return LearningLaw::Integral(Gain(learning, spec, Key(axis, "")), steps);
       }},
      {LearningRuleOf(LearningRule::kAlternating).name,
       [](const LearningSpec& learning, const AxisSpec& spec, int axis, int steps) {
         return LearningLaw::Alternating(Gain(learning, spec, Key(axis, "")), steps);
       }},
      {LearningRuleOf(LearningRule::kAlternatingEigenvalue).name,
       [](const LearningSpec& learning, const AxisSpec& spec, int axis, int steps) {
         return LearningLaw::AlternatingEigenvalue(
             learning.eigenvalue, InputInfluence(learning, spec, Key(axis, "")), steps);
       }},
      {LearningRuleOf(LearningRule::kMatrix).name,
       [](const LearningSpec&, const AxisSpec& spec, int axis, int steps) {
         return MatrixLaw(spec, axis, steps);
       }},
  };
  return factories;
}

std::vector<std::string> LearningRulesWithoutLaw(const LearningLawFactories& factories) {
  std::vector<std::string> missing;
  for (const LearningRuleDescriptor& rule : LearningRules()) {
    if (factories.count(rule.name) == 0) missing.push_back(rule.name);
  }
  return missing;
}

LearningLaw MakeLearningLaw(const AxisConfig& config, const LearningLawFactories& factories) {
  const std::string where = config.source.empty() ? std::string() : config.source + ": ";
  const int steps = config.steps();
  if (steps <= 0) {
    throw ScenarioError(where + "duration: gives p = " + std::to_string(steps) +
                        " steps at sample_time " + FormatNumber(config.sample_time) +
                        "; make duration at least one sample_time");
  }
  const std::string& rule = LearningRuleOf(config.learning.rule).name;
  const auto factory = factories.find(rule);
  if (factory == factories.end()) {
    throw ScenarioError(where + "learning.rule: " + rule +
                        " has no learning law in this build (no factory in "
                        "dlc/learning/learning_law.cc)");
  }
  try {
    return factory->second(config.learning, config.spec, config.axis, steps);
  } catch (const ScenarioError& e) {
    // The helpers name the key; only this level knows the scenario's file.
    throw ScenarioError(where + e.what());
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(where + "learning: " + e.what());
  }
}

LearningLaw MakeLearningLaw(const Scenario& scenario, int axis,
                            const LearningLawFactories& factories) {
  AxisConfig config = AxisConfigOf(scenario, axis);
  // An identifying axis's agent is not given C_iB_i (AxisConfigOf); its law here, for the
  // analysis, is the one of the value the identification is to find (resolved from the plant).
  if (config.spec.identify_input_influence) {
    config.spec.input_influence = scenario.axes[axis].input_influence;
  }
  return MakeLearningLaw(config, factories);
}

LearningLaw MakeLearningLaw(const Scenario& scenario, int axis) {
  return MakeLearningLaw(scenario, axis, BuiltinLearningLawFactories());
}

}  // namespace dlc
