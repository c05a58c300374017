#pragma once

#include <functional>
#include <vector>

#include <Eigen/Dense>

#include "dlc/analysis/sampled_linear_model.h"

namespace dlc {

/// A linear map given by its product x ↦ M x, for operators too large to store.
using LinearMap = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;

/// One axis's learning matrix L_i (p×p, lower-triangular, causal) as the lifted analysis needs
/// it: its products and its diagonal, so that the O(p) rules never become a p×p matrix.
struct AxisLearningOperator {
  LinearMap times;            ///< x ↦ L_i x
  LinearMap transpose_times;  ///< x ↦ L_iᵀ x
  Eigen::VectorXd diagonal;   ///< L_i(k, k), k = 0 .. p-1
};

/// A stored L_i as an operator: the dense cross-check, and tests independent of any rule.
AxisLearningOperator DenseLearningOperator(Eigen::MatrixXd learning);

/// Throws std::invalid_argument naming the mismatch unless the model has steps, a non-empty C,
/// every A(k) n×n, B(k) n×m, and state_axis empty or n entries in -1 .. m-1.
void ValidateSampledModel(const SampledLinearModel& model);

/// P u by the state-space recursion x(k+1) = A(k) x(k) + B(k) u(k), x(0) = 0, whose outputs
/// C x(k+1) are P u in LiftedPlant's order: O(p n (n + m)), no p×p matrix, LTI and LTV alike.
/// Throws std::invalid_argument for an invalid model (ValidateSampledModel) or u.size() != p·m.
Eigen::VectorXd LiftedPlantTimes(const SampledLinearModel& model, const Eigen::VectorXd& u);

/// Pᵀ y by the adjoint recursion, backward in time: λ(p−1) = Cᵀ y(p−1),
/// λ(l) = Cᵀ y(l) + A(l+1)ᵀ λ(l+1), (Pᵀ y)(l) = B(l)ᵀ λ(l). Same cost and checks.
Eigen::VectorXd LiftedPlantTransposeTimes(const SampledLinearModel& model,
                                          const Eigen::VectorXd& y);

/// The model axis `axis` alone sees: B(k)'s column and C's row of that axis, all the states.
/// Its lifted plant is DecoupledLiftedPlant(LiftedPlant(model), m, axis).
SampledLinearModel DecoupledModel(const SampledLinearModel& model, int axis);

/// E = I − P L (e^{j+1} = E e^j) of a sampled model and its axes' learning, by products only:
/// it holds the model (O(p n²)) and the operators, never a p×p matrix.
class LiftedErrorOperator {
 public:
  /// Throws std::invalid_argument unless the model is valid and `learning` has one operator
  /// per axis, each with a diagonal of p entries.
  LiftedErrorOperator(SampledLinearModel model, std::vector<AxisLearningOperator> learning);

  /// E e = e − P (L e).
  Eigen::VectorXd Times(const Eigen::VectorXd& e) const;
  /// Eᵀ e = e − Lᵀ (Pᵀ e).
  Eigen::VectorXd TransposeTimes(const Eigen::VectorXd& e) const;
  /// The lifted L x: each axis's L_i on its own entries (k·m + i), as LiftedLearning places it.
  Eigen::VectorXd LearningTimes(const Eigen::VectorXd& x) const;
  /// Lᵀ x likewise.
  Eigen::VectorXd LearningTransposeTimes(const Eigen::VectorXd& x) const;

  /// p·m, the length of a lifted vector.
  Eigen::Index size() const { return static_cast<Eigen::Index>(model_.steps()) * num_axes(); }
  /// m, the model's axes.
  int num_axes() const { return model_.num_axes(); }
  /// The sampled model whose P it applies.
  const SampledLinearModel& model() const { return model_; }
  /// Each axis's L_i, in axis order.
  const std::vector<AxisLearningOperator>& learning() const { return learning_; }

 private:
  void RequireSize(const Eigen::VectorXd& x, const char* what) const;

  SampledLinearModel model_;
  std::vector<AxisLearningOperator> learning_;
};

}  // namespace dlc
