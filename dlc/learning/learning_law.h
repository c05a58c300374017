#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "dlc/scenario/process_config.h"
#include "dlc/scenario/scenario.h"

namespace dlc {

/// One axis's learning law u^{j+1} = u^j + L e^j (paper-spec §2), with L lower-triangular p×p.
/// Element k of an error vector is e(k+1), of an input vector u(k), k = 0 .. p-1.
///
/// A law stores only what its rule needs, so that p can reach 10^5 and beyond: the diagonal
/// (integral, alternating_eigenvalue, O(p)), the gain (alternating, O(1)), the first column
/// (FromColumn, O(p)); only FromMatrix keeps a dense p×p matrix.
class LearningLaw {
 public:
  /// φ·I.
  static LearningLaw Integral(double gain, int steps);
  /// δu(k) = φ·e(k+1) − δu(k−1): Toeplitz L with first column φ, −φ, φ, …
  static LearningLaw Alternating(double gain, int steps);
  /// Diagonal φ_k = (1 − λ_k)/(C_i B_i), λ_k = +λ for even k, −λ for odd k.
  static LearningLaw AlternatingEigenvalue(double eigenvalue, double input_influence, int steps);
  /// Any lower-triangular L. Throws std::invalid_argument if it is not square lower-triangular.
  static LearningLaw FromMatrix(Eigen::MatrixXd learning_matrix);
  /// Toeplitz lower-triangular L from its first column (kept as the column alone).
  static LearningLaw FromColumn(const Eigen::VectorXd& first_column);

  /// δu = L e: O(p) for the diagonal and alternating laws (the alternating one by its
  /// recursion), O(p²) time and no p×p storage for a Toeplitz column, the dense triangular
  /// product for FromMatrix. Precondition: error.size() == steps().
  Eigen::VectorXd Correction(const Eigen::VectorXd& error) const;
  /// Lᵀ x, at the cost of Correction() (the alternating law by its backward recursion): what the
  /// matrix-free lifted analysis needs for Eᵀ. Precondition: x.size() == steps().
  Eigen::VectorXd TransposedCorrection(const Eigen::VectorXd& x) const;
  /// L(k, k), k = 0 .. p-1, in O(p).
  Eigen::VectorXd diagonal() const;
  /// The lifted p×p matrix L, built on each call except for FromMatrix: O(p²) time and memory
  /// (80 GB at p = 10^5). Only the lifted analysis, itself O(p³), needs it; learning does not.
  Eigen::MatrixXd matrix() const;
  /// p: the size of L and of the vectors it takes.
  int steps() const { return steps_; }

 private:
  enum class Form {
    kDiagonal,     // L = diag(coefficients_)
    kAlternating,  // L Toeplitz with first column gain_, −gain_, gain_, …
    kToeplitz,     // L Toeplitz with first column coefficients_
    kDense,        // L = dense_
  };
  LearningLaw(Form form, int steps) : form_(form), steps_(steps) {}

  Form form_;
  int steps_;
  double gain_ = 0.0;              // kAlternating only
  Eigen::VectorXd coefficients_;   // kDiagonal, kToeplitz: p entries
  Eigen::MatrixXd dense_;          // kDense only: p×p, lower-triangular
};

/// The gain φ = (1 − λ)/(C_i B_i) unless the axis gives φ directly.
/// Precondition for the computed case: axis.input_influence is set and non-zero.
double LearningGain(const LearningSpec& learning, const AxisSpec& axis);

/// Builds axis `axis`'s law under one rule from its spec, the learning spec and p (> 0).
/// Throws ScenarioError naming the key (without the file) when the axis lacks what the rule
/// needs, or std::invalid_argument from the law itself.
using LearningLawFactory = LearningLaw (*)(const LearningSpec& learning, const AxisSpec& spec,
                                           int axis, int steps);

/// Learning law factories by rule name (LearningRuleDescriptor::name, dlc/scenario/learning_rules.h).
using LearningLawFactories = std::map<std::string, LearningLawFactory>;

/// The law of every rule, the table MakeLearningLaw(scenario, axis) uses.
const LearningLawFactories& BuiltinLearningLawFactories();

/// The rules of LearningRules() that `factories` cannot build, in LearningRules() order.
std::vector<std::string> LearningRulesWithoutLaw(const LearningLawFactories& factories);

/// The law a scenario gives axis `axis` (its rule, gain and p), built by `factories`; for an
/// identifying axis, the law of the C_iB_i resolved from the plant (what the analysis assumes
/// the identification finds; its learner makes its own, MakeAxisLearner). Throws
/// ScenarioError when the axis lacks what its rule needs (input_influence, a learning matrix of
/// size p, ...) or when `factories` has no law for the rule.
LearningLaw MakeLearningLaw(const Scenario& scenario, int axis,
                            const LearningLawFactories& factories);

/// MakeLearningLaw with BuiltinLearningLawFactories().
LearningLaw MakeLearningLaw(const Scenario& scenario, int axis);

/// The law an agent's configuration gives it, built by `factories`; the scenario forms above
/// take the axis's part of the scenario (AxisConfigOf) and come here. Throws like them.
LearningLaw MakeLearningLaw(const AxisConfig& config, const LearningLawFactories& factories);

}  // namespace dlc
