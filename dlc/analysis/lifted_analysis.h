#pragma once

#include <vector>

#include <Eigen/Dense>

#include "dlc/analysis/sampled_linear_model.h"

namespace dlc {

/// Lifted (stacked) vectors are ordered time step by time step: index k·m + i holds axis i at
/// step k (inputs u_i(k), outputs y_i(k+1)), k = 0 .. p-1, for m axes.

/// P with δy = P δu: block (k, l) = C Φ(k+1, l+1) B(l) for l <= k, zero above (eqs. 4-5).
Eigen::MatrixXd LiftedPlant(const SampledLinearModel& model);
/// The lifted plant axis `axis` alone sees: the (axis, axis) entries of P's blocks (p×p).
Eigen::MatrixXd DecoupledLiftedPlant(const Eigen::MatrixXd& lifted_plant, int num_axes, int axis);
/// Block-diagonal per time step across axes (eq. 19): entry (k·m+i, l·m+i) = L_i(k, l).
Eigen::MatrixXd LiftedLearning(const std::vector<Eigen::MatrixXd>& axis_learning);

/// One axis alone (decoupled: the other axes' influence left out), from spec §5.
struct AxisAnalysis {
  /// @{
  /// The decoupled axis: E = I − P L (p×p); empty from AnalyzeLiftedMatrixFree().
  Eigen::MatrixXd P, L, E;
  /// @}
  double gain = 0.0;                 ///< L_i(0, 0): φ for every named rule (φ_0 for alternating_eigenvalue)
  double spectral_radius = 0.0;     ///< of E_i: below 1 means the axis alone converges
  double max_singular_value = 0.0;  ///< of E_i: below 1 means monotone decay of ‖e_i‖₂
  /// Relative error bound of max_singular_value: 0 for the dense SVD (exact to rounding), the
  /// Lanczos bound on the matrix-free path.
  double max_singular_value_bound = 0.0;
  Eigen::VectorXd condition;         ///< (17) per step: |1 − c_i B_i(k) L_i(k,k)|, k = 0..p-1
};

/// The whole coupled plant with every axis's learning (spec §5), and each axis alone.
struct LiftedAnalysis {
  /// @{
  /// Coupled: E = I − P L, e^j = E e^{j−1} (eqs. 6-7); empty from AnalyzeLiftedMatrixFree().
  Eigen::MatrixXd P, L, E;
  /// @}
  double spectral_radius = 0.0;      ///< of E: below 1 means convergence
  double max_singular_value = 0.0;   ///< of E: below 1 means monotone decay of ‖e‖₂
  double max_singular_value_bound = 0.0;  ///< as AxisAnalysis::max_singular_value_bound
  std::vector<AxisAnalysis> axes;  ///< each axis decoupled, in axis order
  /// (21) per step: the largest |eigenvalue| of I − C B(k) Λ(k), Λ(k) = diag_i L_i(k,k).
  Eigen::VectorXd coupled_condition;
  double decoupled_condition_max = 0.0;  ///< max over axes and steps of (17)
  double coupled_condition_max = 0.0;    ///< max over steps of (21)
};

/// The full analysis of spec §5 from the dense lifted matrices: O((pm)³) time, O((pm)²) memory;
/// the cross-check of AnalyzeLiftedMatrixFree() (dlc/analysis/matrix_free_lifted.h).
/// Preconditions: one p×p L per axis, p == model.steps().
LiftedAnalysis AnalyzeLifted(const SampledLinearModel& model,
                             const std::vector<Eigen::MatrixXd>& axis_learning);

/// (17) for axis `axis`: |1 − (C B(k))_ii L_i(k,k)| per step, from L_i's diagonal (p entries).
Eigen::VectorXd DecoupledCondition(const SampledLinearModel& model, int axis,
                                   const Eigen::VectorXd& learning_diagonal);
/// (21): ρ(I − C B(k) Λ(k)) per step, Λ(k) = diag_i L_i(k,k), from each axis's diagonal. With
/// causal L_i these are E's diagonal blocks, so its maximum is E's spectral radius.
Eigen::VectorXd CoupledCondition(const SampledLinearModel& model,
                                 const std::vector<Eigen::VectorXd>& learning_diagonals);

/// For sampled continuous plants: |B(k)_{ji}| / |B(k)_{main(i), i}|, the coupling terms of each
/// input column against its largest (main) entry, per step (rows k, columns flattened j·m+i).
Eigen::MatrixXd CouplingRatios(const SampledLinearModel& model);
/// Eigenvalues of each A(k) (rows k, one column per eigenvalue).
Eigen::MatrixXcd StepEigenvalues(const SampledLinearModel& model);

}  // namespace dlc
