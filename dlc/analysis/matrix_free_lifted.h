#pragma once

#include <vector>

#include <Eigen/Dense>

#include "dlc/analysis/lifted_analysis.h"
#include "dlc/analysis/lifted_operator.h"
#include "dlc/analysis/sampled_linear_model.h"

namespace dlc {

/// How closely AnalyzeLiftedMatrixFree() pins σ_max.
struct MatrixFreeOptions {
  /// Relative error bound on each σ_max: Lanczos on EᵀE runs until its Ritz residual r satisfies
  /// r <= this · θ, which bounds |σ − √θ| / √θ by it (an eigenvalue of EᵀE lies within r of θ).
  double relative_tolerance = 1e-10;
  /// Lanczos basis (memory p·m × this doubles), see LanczosOptions.
  int basis_size = 64;
  /// Lanczos restarts before it gives up (see LanczosOptions).
  int max_restarts = 200;
};

/// σ_max of E = `error` as √λ_max(EᵀE), by Lanczos (LargestEigenvalue) on EᵀE.
struct SingularValueEstimate {
  double value = 0.0;           ///< √θ of the largest Ritz value θ: never above σ_max
  double relative_bound = 0.0;  ///< residual / θ: bounds |σ_max − value| / value once converged
  int products = 0;             ///< products with EᵀE
  bool converged = false;       ///< relative_bound <= options.relative_tolerance
};

/// σ_max(E) to options.relative_tolerance, or, when Lanczos does not get there within
/// options.max_restarts, the estimate reached (converged false; value a lower bound).
SingularValueEstimate EstimateMaxSingularValue(const LiftedErrorOperator& error,
                                               const MatrixFreeOptions& options = {});

/// The largest p·m whose E LiftedSpectralRadius() assembles for a non-causal L: E is then
/// (p·m)² doubles (128 MB here) and its eigenvalues O((p·m)³) (about a minute here).
inline constexpr long long kAssembledSpectralSizeMax = 4000;

/// ρ(E). With every L_i causal, exactly from E's diagonal blocks I − C B(k) Λ(k) in O(p m³)
/// (CoupledCondition). With a non-causal L_i (phase lead, norm-optimal) E is not block
/// triangular and no O(p) formula holds: E is assembled column by column from p·m products
/// and its eigenvalues computed densely, block by block (ReducibleSpectralRadius());
/// std::invalid_argument, naming the memory it would need, above kAssembledSpectralSizeMax.
double LiftedSpectralRadius(const LiftedErrorOperator& error);

/// The analysis of AnalyzeLifted() without any p×p matrix, in O(p) memory and O(p) time per
/// product (LiftedErrorOperator): σ_max(E) and each decoupled σ_max(E_i) by Lanczos on EᵀE; the
/// spectral radius, exactly as the dense path's, from E's diagonal blocks I − C B(k) Λ(k)
/// (condition (21); (17) for each axis) when the L_i are causal, else LiftedSpectralRadius()
/// (which does hold E, see there). P, L and E of the result (and of its axes) stay empty;
/// max_singular_value_bound holds the bound reached. Throws std::invalid_argument like
/// LiftedErrorOperator, and std::runtime_error naming the bound reached when Lanczos does not
/// reach the tolerance within its restarts.
LiftedAnalysis AnalyzeLiftedMatrixFree(const SampledLinearModel& model,
                                       const std::vector<AxisLearningOperator>& axis_learning,
                                       const MatrixFreeOptions& options = {});

/// The predicted transient ‖E^j e¹‖₂ for j = 0 .. repetitions-1 (element j: repetition j + 1),
/// each step one product `error_times` (E e: LiftedErrorOperator::Times, or a dense E).
/// Precondition: repetitions >= 0.
std::vector<double> PredictedErrorNorms(const LinearMap& error_times,
                                        const Eigen::VectorXd& first_error, int repetitions);

}  // namespace dlc
