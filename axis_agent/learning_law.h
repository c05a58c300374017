#pragma once

#include <Eigen/Dense>

#include "core/scenario.h"

namespace dlc {

/// One axis's learning law u^{j+1} = u^j + L e^j (paper-spec §2), with L lower-triangular p×p.
/// Element k of an error vector is e(k+1), of an input vector u(k), k = 0 .. p-1.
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
  /// Toeplitz lower-triangular L from its first column.
  static LearningLaw FromColumn(const Eigen::VectorXd& first_column);

  /// δu = L e, computed recursively (O(p)) for the alternating rule. Precondition:
  /// error.size() == steps().
  Eigen::VectorXd Correction(const Eigen::VectorXd& error) const;
  /// The lifted p×p matrix L.
  const Eigen::MatrixXd& matrix() const { return matrix_; }
  int steps() const { return static_cast<int>(matrix_.rows()); }

 private:
  enum class Form { kDiagonal, kAlternating, kGeneral };
  LearningLaw(Form form, Eigen::MatrixXd matrix) : form_(form), matrix_(std::move(matrix)) {}
  Form form_;
  Eigen::MatrixXd matrix_;
};

/// The gain φ = (1 − λ)/(C_i B_i) unless the axis gives φ directly.
/// Precondition for the computed case: axis.input_influence is set and non-zero.
double LearningGain(const LearningSpec& learning, const AxisSpec& axis);

/// The law a scenario gives axis `axis` (its rule, gain and p). Throws ScenarioError when the
/// axis lacks what its rule needs (input_influence, a learning matrix of size p, ...).
LearningLaw MakeLearningLaw(const Scenario& scenario, int axis);

}  // namespace dlc
