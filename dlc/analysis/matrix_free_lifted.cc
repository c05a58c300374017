#include "dlc/analysis/matrix_free_lifted.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "dlc/analysis/largest_eigenvalue.h"
#include "dlc/analysis/reducible_spectral_radius.h"
#include "dlc/common/text_format.h"

namespace dlc {
namespace {

// σ_max of E, or std::runtime_error naming `what` when Lanczos does not reach the tolerance.
SingularValueEstimate MaxSingularValue(const LiftedErrorOperator& error,
                                       const MatrixFreeOptions& options, const std::string& what) {
  const SingularValueEstimate result = EstimateMaxSingularValue(error, options);
  if (!result.converged) {
    throw std::runtime_error("matrix-free analysis: σ_max of " + what + " reached only " +
                             FormatNumber(result.relative_bound) + " relative after " +
                             std::to_string(result.products) + " products (tolerance " +
                             FormatNumber(options.relative_tolerance) +
                             "): its largest singular values lie too close together; analyze "
                             "fewer steps, or use --method dense while p·m is a few thousand");
  }
  return result;
}

bool AllCausal(const std::vector<AxisLearningOperator>& learning) {
  return std::all_of(learning.begin(), learning.end(),
                     [](const AxisLearningOperator& op) { return op.causal; });
}

}  // namespace

double LiftedSpectralRadius(const LiftedErrorOperator& error) {
  const std::vector<AxisLearningOperator>& learning = error.learning();
  if (AllCausal(learning)) {
    std::vector<Eigen::VectorXd> diagonals;
    for (const AxisLearningOperator& op : learning) diagonals.push_back(op.diagonal);
    return CoupledCondition(error.model(), diagonals).maxCoeff();
  }
  const Eigen::Index size = error.size();
  if (size > kAssembledSpectralSizeMax) {
    throw std::invalid_argument(
        "lifted analysis: the spectral radius of a non-causal learning law (lead, norm_optimal) "
        "needs E whole: p·m = " + std::to_string(size) + " would need " +
        FormatNumber(8.0 * static_cast<double>(size) * size / 1e6, 4) + " MB; it is limited to "
        "p·m <= " + std::to_string(kAssembledSpectralSizeMax) +
        " (fewer samples, or causal laws)");
  }
  Eigen::MatrixXd assembled(size, size);
  Eigen::VectorXd unit = Eigen::VectorXd::Zero(size);
  for (Eigen::Index j = 0; j < size; ++j) {
    unit(j) = 1.0;
    assembled.col(j) = error.Times(unit);
    unit(j) = 0.0;
  }
  return ReducibleSpectralRadius(assembled);
}

SingularValueEstimate EstimateMaxSingularValue(const LiftedErrorOperator& error,
                                               const MatrixFreeOptions& options) {
  LanczosOptions lanczos;
  lanczos.relative_tolerance = options.relative_tolerance;
  lanczos.basis_size = options.basis_size;
  lanczos.max_restarts = options.max_restarts;
  const EigenvalueEstimate gram = LargestEigenvalue(
      [&error](const Eigen::VectorXd& x) { return error.TransposeTimes(error.Times(x)); },
      error.size(), lanczos);
  SingularValueEstimate result;
  result.value = std::sqrt(std::max(gram.value, 0.0));
  result.relative_bound = gram.value > 0.0 ? gram.residual / gram.value : 0.0;
  result.products = gram.products;
  result.converged = gram.converged;
  return result;
}

LiftedAnalysis AnalyzeLiftedMatrixFree(const SampledLinearModel& model,
                                       const std::vector<AxisLearningOperator>& axis_learning,
                                       const MatrixFreeOptions& options) {
  const LiftedErrorOperator coupled(model, axis_learning);  // checks model and operators
  const int m = model.num_axes();

  LiftedAnalysis result;
  const SingularValueEstimate coupled_sigma = MaxSingularValue(coupled, options, "E");
  result.max_singular_value = coupled_sigma.value;
  result.max_singular_value_bound = coupled_sigma.relative_bound;

  std::vector<Eigen::VectorXd> diagonals;
  for (int i = 0; i < m; ++i) {
    AxisAnalysis axis;
    diagonals.push_back(axis_learning[i].diagonal);
    axis.gain = diagonals.back()(0);
    axis.condition = DecoupledCondition(model, i, diagonals.back());
    const LiftedErrorOperator alone(DecoupledModel(model, i), {axis_learning[i]});
    // E_i is lower-triangular with diagonal 1 − (C B(k))_ii L_i(k,k) for a causal L_i: (17)
    // is its spectrum.
    axis.spectral_radius =
        axis_learning[i].causal ? axis.condition.maxCoeff() : LiftedSpectralRadius(alone);
    const SingularValueEstimate sigma = MaxSingularValue(alone, options, "E_" + std::to_string(i));
    axis.max_singular_value = sigma.value;
    axis.max_singular_value_bound = sigma.relative_bound;
    result.decoupled_condition_max =
        std::max(result.decoupled_condition_max, axis.condition.maxCoeff());
    result.axes.push_back(std::move(axis));
  }
  result.coupled_condition = CoupledCondition(model, diagonals);
  result.coupled_condition_max = result.coupled_condition.maxCoeff();
  result.spectral_radius =
      AllCausal(axis_learning) ? result.coupled_condition_max : LiftedSpectralRadius(coupled);
  return result;
}

std::vector<double> PredictedErrorNorms(const LinearMap& error_times,
                                        const Eigen::VectorXd& first_error, int repetitions) {
  if (repetitions < 0) {
    throw std::invalid_argument("predicted error norms: repetitions must be >= 0 (got " +
                                std::to_string(repetitions) + ")");
  }
  std::vector<double> norms;
  norms.reserve(repetitions);
  Eigen::VectorXd error = first_error;
  for (int j = 0; j < repetitions; ++j) {
    if (j > 0) error = error_times(error);
    norms.push_back(error.norm());
  }
  return norms;
}

}  // namespace dlc
