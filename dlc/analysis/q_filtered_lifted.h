#pragma once

#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "dlc/analysis/lifted_operator.h"
#include "dlc/analysis/matrix_free_lifted.h"
#include "dlc/analysis/sampled_linear_model.h"
#include "dlc/analysis/zero_phase_filter.h"

namespace dlc {

/// The lifted Q of a learning with Q-filters: each axis's zero-phase filter (ZeroPhaseFilter)
/// on its own entries k·m + i of a lifted input, block-diagonal across axes; an axis without a
/// filter passes its entries through.
class LiftedQFilter {
 public:
  /// One entry per axis (nullopt: no filter). Throws std::invalid_argument when p is not
  /// longer than a filter's padlen.
  LiftedQFilter(int steps, std::vector<std::optional<ZeroPhaseFilter>> axes);

  /// Q x: O(p) per filtered axis.
  Eigen::VectorXd Times(const Eigen::VectorXd& x) const;
  /// Qᵀ x, by each filter's adjoint (ZeroPhaseFilter::ApplyTransposed), at the same cost.
  Eigen::VectorXd TransposeTimes(const Eigen::VectorXd& x) const;
  /// Whether any axis has a filter.
  bool any() const;
  /// p·m.
  Eigen::Index size() const { return static_cast<Eigen::Index>(steps_) * num_axes(); }
  /// m.
  int num_axes() const { return static_cast<int>(axes_.size()); }

 private:
  int steps_;
  std::vector<std::optional<ZeroPhaseFilter>> axes_;
};

/// M = Q(I − L P), the map of a Q-filtered learning on its inputs: with u^{j+1} = Q(u^j + L e^j)
/// and e^j = r − P u^j (r the error of a zero input), u^{j+1} = M u^j + Q L r, so the inputs
/// converge, to u_∞ = (I − M)⁻¹ Q L r, iff ρ(M) < 1, and ‖u^j − u_∞‖₂ falls monotonically when
/// σ_max(M) < 1 (Bristow, Tharayil and Alleyne 2006). Q acts on inputs, so it is L P, not the
/// P L of E = I − P L, that it multiplies: without filters ρ(I − L P) = ρ(I − P L) (L P and P L
/// share their eigenvalues), but not the singular values. Products only, as LiftedErrorOperator.
class QFilteredInputOperator {
 public:
  /// Throws std::invalid_argument like LiftedErrorOperator, or when q's axes are not the model's.
  QFilteredInputOperator(SampledLinearModel model, std::vector<AxisLearningOperator> learning,
                         LiftedQFilter q);
  /// M x = Q(x − L P x).
  Eigen::VectorXd Times(const Eigen::VectorXd& x) const;
  /// Mᵀ y = z − Pᵀ Lᵀ z, z = Qᵀ y.
  Eigen::VectorXd TransposeTimes(const Eigen::VectorXd& y) const;
  /// The inputs of the next repetition from those of this one and its error: Q(u + L e).
  Eigen::VectorXd NextInput(const Eigen::VectorXd& u, const Eigen::VectorXd& e) const;
  /// P u (LiftedPlantTimes).
  Eigen::VectorXd PlantTimes(const Eigen::VectorXd& u) const;
  /// p·m.
  Eigen::Index size() const { return error_.size(); }

 private:
  LiftedErrorOperator error_;  // the model and the L_i
  LiftedQFilter q_;
};

/// The largest p·m whose ρ(M) AnalyzeQFiltered computes (M's eigenvalues, dense: O((pm)³)).
inline constexpr long long kQFilteredSpectralRadiusSize = 1500;

/// ρ and σ_max of M = Q(I − L P).
struct QFilteredAnalysis {
  /// ρ(M) from its dense eigenvalues, up to kQFilteredSpectralRadiusSize; beyond, σ_max(M)
  /// (an upper bound of ρ) and spectral_radius_is_bound is set.
  double spectral_radius = 0.0;
  bool spectral_radius_is_bound = false;  ///< spectral_radius is σ_max, an upper bound of ρ
  double max_singular_value = 0.0;  ///< σ_max(M), Lanczos on MᵀM
  double max_singular_value_bound = 0.0;  ///< its relative error bound
  bool max_singular_value_settled = false;  ///< Lanczos reached the tolerance
};

/// ρ(M) (dense up to kQFilteredSpectralRadiusSize) and σ_max(M) (matrix-free: O(p) memory).
/// A dense eigenvalue of a far-from-normal M is sensitive to rounding (without filters I − L P
/// is triangular with a repeated diagonal, whose computed spectrum can be off by 10 %: there
/// CheckLearningRequirement takes ρ from the diagonal, exactly); σ_max is well-conditioned.
QFilteredAnalysis AnalyzeQFiltered(const QFilteredInputOperator& m,
                                   const MatrixFreeOptions& options = {});

/// The inputs' and errors' course under Q-filtered learning from repetition 1's input u¹ and
/// error e¹: u^{j+1} = Q(u^j + L e^j), e^{j+1} = e¹ − P (u^{j+1} − u¹). Element j of the result
/// is ‖e^{j+1}‖₂, j = 0 .. repetitions − 1. Precondition: repetitions >= 0.
std::vector<double> PredictedQFilteredErrorNorms(const QFilteredInputOperator& m,
                                                 const Eigen::VectorXd& first_input,
                                                 const Eigen::VectorXd& first_error,
                                                 int repetitions);

}  // namespace dlc
