#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "dlc/analysis/lifted_operator.h"
#include "dlc/analysis/sampled_linear_model.h"

namespace dlc {

/// The scenario key that sets a part of the learning, and what to do with it: what a forecast
/// names as the cause when the lifted E says learning diverges or its transient grows.
struct LearningKey {
  std::string key;  ///< e.g. "axes.0.gain", "learning.eigenvalue", "plant.coupling"
  std::string fix;  ///< e.g. "choose a gain with |1 - C_0B_0 gain| < 1"
};

/// What to blame: the key behind each axis's own L_i, and behind the coupling between axes.
struct LearningKeys {
  std::vector<LearningKey> axes;  ///< one per axis
  LearningKey coupling;  ///< the key behind the coupling (e.g. plant.coupling)
};

/// What the lifted analysis predicts of a run before it starts (the guard of dlc simulate, dlc
/// launch and the coordinator): e^{j+1} = E e^j converges iff the spectral radius ρ(E) < 1, and
/// ‖e‖₂ decays monotonically when σ_max(E) < 1.
struct LearningForecast {
  double spectral_radius = 0.0;  ///< ρ(E)
  /// σ_max(E) (Lanczos); when not settled, the estimate reached, which is a lower bound.
  double max_singular_value = 0.0;
  bool max_singular_value_settled = true;  ///< whether Lanczos reached its tolerance
  bool has_max_singular_value = false;  ///< false: only ρ was asked for, or p·m too large
  /// p·m when σ_max was left out for it (above kForecastSingularValueSize), else 0.
  long long skipped_size = 0;
  /// When ρ >= 1: the key that makes it so, and the figure that shows it.
  LearningKey divergence;
  std::string divergence_why;  ///< that figure, in words: an axis's own loop, or the coupling
  /// When σ_max >= 1: likewise for the transient.
  LearningKey growth;
  std::string growth_why;  ///< likewise, e.g. "axis 0's own loop σ_max 5.223"

  /// True when ρ(E) >= 1 (or not a number): learning diverges.
  bool diverges() const { return !(spectral_radius < 1.0); }
  /// True when σ_max(E) was computed and is >= 1: ‖e‖₂ may grow before it decays.
  bool may_grow() const { return has_max_singular_value && !(max_singular_value < 1.0); }
};

/// ρ(E) in O(p m³) from E's diagonal blocks I − C B(k) Λ(k) (CoupledCondition), and when it is
/// >= 1 its cause: the first axis whose own loop, max_k |1 − (C B(k))_ii L_i(k,k)|
/// (DecoupledCondition), is >= 1 (keys.axes[i]), else the coupling (keys.coupling).
/// Preconditions: one diagonal of p entries and one key per axis.
LearningForecast ForecastDivergence(const SampledLinearModel& model,
                                    const std::vector<Eigen::VectorXd>& learning_diagonals,
                                    const LearningKeys& keys);

/// The largest p·m for which ForecastLearning computes σ_max: Lanczos needs up to a hundred
/// products per run, each O(p), and the guard must not delay a long run (at p = 10^5 it took
/// seconds; `dlc analyze --method matrix-free` computes it at any p).
inline constexpr long long kForecastSingularValueSize = 20000;

/// ForecastDivergence and, up to kForecastSingularValueSize, σ_max(E) matrix-free
/// (EstimateMaxSingularValue, O(p) memory and time per product, to 1e-6 relative, at most 96
/// products); when σ_max >= 1, its cause: the first axis whose decoupled σ_max(E_i) >= 1 (one
/// more Lanczos run per axis, until one is found), else the coupling.
/// Preconditions as LiftedErrorOperator's, and one key per axis.
LearningForecast ForecastLearning(const SampledLinearModel& model,
                                  const std::vector<AxisLearningOperator>& learning,
                                  const LearningKeys& keys);

/// One line of the figures and what they mean, e.g. Example 1's "predicted by the lifted
/// analysis: spectral radius 0.66 < 1: learning converges; σ_max 10.85 >= 1: |e| may grow
/// before it decays (axis 0's own loop σ_max 5.223: learning.eigenvalue)".
std::string ForecastLine(const LearningForecast& forecast);

/// One line when learning will diverge (ρ >= 1), naming the key, the figure and the fix; empty
/// otherwise.
std::string ForecastWarning(const LearningForecast& forecast);

}  // namespace dlc
