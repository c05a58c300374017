#include "dlc/analysis/learning_forecast.h"

#include <stdexcept>
#include <utility>

#include "dlc/analysis/lifted_analysis.h"
#include "dlc/analysis/matrix_free_lifted.h"
#include "dlc/common/text_format.h"

namespace dlc {
namespace {

void RequireOneKeyPerAxis(const SampledLinearModel& model, const LearningKeys& keys,
                          std::size_t axes) {
  if (keys.axes.size() != static_cast<std::size_t>(model.num_axes()) ||
      axes != keys.axes.size()) {
    throw std::invalid_argument("learning forecast: " + std::to_string(keys.axes.size()) +
                                " keys and " + std::to_string(axes) +
                                " learning operators for a model of " +
                                std::to_string(model.num_axes()) + " axes");
  }
}

// A guard, not the analysis: it prints four digits and must not delay a run, so Lanczos gets
// at most 32 + 4 · 16 products (a lower bound of σ_max when unsettled, said so): at p = 10^5
// an unsettled run of 20 restarts took a minute (dlc analyze pins σ_max to 1e-10).
MatrixFreeOptions GuardOptions() {
  MatrixFreeOptions options;
  options.relative_tolerance = 1e-6;
  options.basis_size = 32;
  options.max_restarts = 4;
  return options;
}

std::string AxisLoop(int axis) { return "axis " + std::to_string(axis) + "'s own loop"; }

// ForecastDivergence for a non-causal L_i (lead, norm_optimal), whose E is not block
// triangular: ρ of E, and of each E_i, from LiftedSpectralRadius().
LearningForecast ForecastNonCausal(const SampledLinearModel& model,
                                   const std::vector<AxisLearningOperator>& learning,
                                   const LearningKeys& keys) {
  LearningForecast forecast;
  forecast.spectral_radius = LiftedSpectralRadius(LiftedErrorOperator(model, learning));
  if (!forecast.diverges()) return forecast;
  for (int i = 0; i < model.num_axes(); ++i) {
    const double own =
        LiftedSpectralRadius(LiftedErrorOperator(DecoupledModel(model, i), {learning[i]}));
    if (!(own < 1.0)) {
      forecast.divergence = keys.axes[i];
      forecast.divergence_why = AxisLoop(i) + " spectral radius " + FormatNumber(own, 4);
      return forecast;
    }
  }
  forecast.divergence = keys.coupling;
  forecast.divergence_why = "every axis's own loop is below 1: the coupling between the axes "
                            "makes it";
  return forecast;
}

}  // namespace

LearningForecast ForecastDivergence(const SampledLinearModel& model,
                                    const std::vector<Eigen::VectorXd>& learning_diagonals,
                                    const LearningKeys& keys) {
  RequireOneKeyPerAxis(model, keys, learning_diagonals.size());
  LearningForecast forecast;
  forecast.spectral_radius = CoupledCondition(model, learning_diagonals).maxCoeff();
  if (!forecast.diverges()) return forecast;
  for (int i = 0; i < model.num_axes(); ++i) {
    // E_i is lower-triangular: its spectrum is its diagonal, (17).
    const double own = DecoupledCondition(model, i, learning_diagonals[i]).maxCoeff();
    if (!(own < 1.0)) {
      forecast.divergence = keys.axes[i];
      forecast.divergence_why = AxisLoop(i) + " max_k |1 - C_" + std::to_string(i) + "B_" +
                                std::to_string(i) + "(k) L_" + std::to_string(i) +
                                "(k,k)| = " + FormatNumber(own, 4);
      return forecast;
    }
  }
  forecast.divergence = keys.coupling;
  forecast.divergence_why = "every axis's own loop is below 1: the coupling between the axes "
                            "(C B(k) off its diagonal) makes it";
  return forecast;
}

LearningForecast ForecastLearning(const SampledLinearModel& model,
                                  const std::vector<AxisLearningOperator>& learning,
                                  const LearningKeys& keys) {
  RequireOneKeyPerAxis(model, keys, learning.size());
  std::vector<Eigen::VectorXd> diagonals;
  diagonals.reserve(learning.size());
  bool causal = true;
  for (const AxisLearningOperator& op : learning) {
    diagonals.push_back(op.diagonal);
    causal = causal && op.causal;
  }
  LearningForecast forecast =
      causal ? ForecastDivergence(model, diagonals, keys) : ForecastNonCausal(model, learning, keys);

  const long long size = static_cast<long long>(model.steps()) * model.num_axes();
  if (size > kForecastSingularValueSize) {
    forecast.skipped_size = size;
    return forecast;
  }
  const MatrixFreeOptions options = GuardOptions();
  const SingularValueEstimate sigma =
      EstimateMaxSingularValue(LiftedErrorOperator(model, learning), options);
  forecast.has_max_singular_value = true;
  forecast.max_singular_value = sigma.value;
  forecast.max_singular_value_settled = sigma.converged;
  if (!forecast.may_grow()) return forecast;
  for (int i = 0; i < model.num_axes(); ++i) {
    const SingularValueEstimate own = EstimateMaxSingularValue(
        LiftedErrorOperator(DecoupledModel(model, i), {learning[i]}), options);
    if (!(own.value < 1.0)) {
      forecast.growth = keys.axes[i];
      forecast.growth_why = AxisLoop(i) + " σ_max " + FormatNumber(own.value, 4);
      return forecast;
    }
  }
  forecast.growth = keys.coupling;
  forecast.growth_why = "every axis's own loop is below 1: the coupling between the axes";
  return forecast;
}

std::string ForecastLine(const LearningForecast& forecast) {
  std::string line = "predicted by the lifted analysis: spectral radius " +
                     FormatNumber(forecast.spectral_radius, 4) +
                     (forecast.diverges() ? " >= 1: learning diverges (" +
                                                forecast.divergence.key + ")"
                                          : " < 1: learning converges");
  if (forecast.skipped_size > 0) {
    return line + "; σ_max not computed at p·m = " + std::to_string(forecast.skipped_size) +
           " (dlc analyze --method matrix-free computes it)";
  }
  if (!forecast.has_max_singular_value) return line;
  const std::string sigma = (forecast.max_singular_value_settled ? "" : ">= ") +
                            FormatNumber(forecast.max_singular_value, 4);
  if (forecast.may_grow()) {
    line += "; σ_max " + sigma + " >= 1: |e| may grow before it " +
            (forecast.diverges() ? "runs away" : "decays") + " (" + forecast.growth_why + ": " +
            forecast.growth.key + ")";
  } else if (forecast.max_singular_value_settled) {
    line += "; σ_max " + sigma + " < 1: |e| decays monotonically";
  } else {
    line += "; σ_max not settled (Lanczos reached " + sigma + ")";
  }
  return line;
}

std::string ForecastWarning(const LearningForecast& forecast) {
  if (!forecast.diverges()) return {};
  return "warning: learning will diverge: spectral radius " +
         FormatNumber(forecast.spectral_radius, 4) + " >= 1 because of " +
         forecast.divergence.key + " (" + forecast.divergence_why + "); " +
         forecast.divergence.fix + " (limits.max_error stops the run when it runs away)";
}

}  // namespace dlc
