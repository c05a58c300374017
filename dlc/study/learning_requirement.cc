#include "dlc/study/learning_requirement.h"

#include <optional>
#include <string>
#include <vector>

#include "dlc/analysis/learning_forecast.h"
#include "dlc/analysis/lifted_analysis.h"
#include "dlc/analysis/matrix_free_lifted.h"
#include "dlc/common/text_format.h"
#include "dlc/learning/learning_law.h"
#include "dlc/study/study.h"

namespace dlc {
namespace {

constexpr char kKey[] = "learning.require";

[[noreturn]] void Refuse(const Scenario& scenario, const std::string& why) {
  throw ScenarioError(scenario.source + ": " + kKey + ": " + why);
}

const char* Fix() {
  return "; lower the gains (learning.eigenvalue nearer 1), low-pass the learning "
         "(axes.N.q_filter), or drop learning.require";
}

}  // namespace

LiftedQFilter LiftedQFilterOf(const Scenario& scenario) {
  std::vector<std::optional<ZeroPhaseFilter>> axes;
  for (const AxisSpec& axis : scenario.axes) {
    axes.emplace_back();
    if (axis.q_filter) axes.back().emplace(axis.q_filter->Filter());
  }
  return LiftedQFilter(scenario.steps(), std::move(axes));
}

QFilteredInputOperator QFilteredOperatorOf(const Scenario& scenario, const Plant& plant) {
  return QFilteredInputOperator(plant.Linearize(scenario.learning.output),
                                LearningOperators(scenario), LiftedQFilterOf(scenario));
}

bool HasQFilter(const Scenario& scenario) {
  for (const AxisSpec& axis : scenario.axes) {
    if (axis.q_filter) return true;
  }
  return false;
}

void CheckLearningRequirement(const Scenario& scenario, const Plant& plant) {
  const LearningRequirement require = scenario.learning.require;
  if (require == LearningRequirement::kNone) return;
  const bool monotonic = require == LearningRequirement::kMonotonic;
  const std::string asked = monotonic ? "monotonic" : "asymptotic";
  const bool filtered = HasQFilter(scenario);
  const std::string op = filtered ? "Q(I - LP)" : "I - PL";

  double rho = 0.0, sigma = 0.0;
  bool rho_is_bound = false, sigma_settled = true;
  if (filtered) {
    const QFilteredAnalysis analysis = AnalyzeQFiltered(QFilteredOperatorOf(scenario, plant));
    rho = analysis.spectral_radius;
    rho_is_bound = analysis.spectral_radius_is_bound;
    sigma = analysis.max_singular_value;
    sigma_settled = analysis.max_singular_value_settled;
  } else {
    const SampledLinearModel model = plant.Linearize(scenario.learning.output);
    std::vector<Eigen::VectorXd> diagonals;
    for (int i = 0; i < scenario.num_axes(); ++i) {
      diagonals.push_back(MakeLearningLaw(scenario, i).diagonal());
    }
    rho = CoupledCondition(model, diagonals).maxCoeff();
    if (monotonic) {
      const SingularValueEstimate estimate =
          EstimateMaxSingularValue(LiftedErrorOperator(model, LearningOperators(scenario)));
      sigma = estimate.value;
      sigma_settled = estimate.converged;
    }
  }
  if (!(rho < 1.0) && !rho_is_bound) {
    Refuse(scenario, asked + ", but the spectral radius of " + op + " is " + FormatNumber(rho, 6) +
                         " >= 1: learning diverges" + Fix());
  }
  if (monotonic) {
    if (!(sigma < 1.0)) {
      Refuse(scenario, "monotonic, but σ_max(" + op + ") = " + FormatNumber(sigma, 6) +
                           " >= 1: " + (filtered ? "|u - u_inf|" : "|e|") +
                           " may grow before it decays (spectral radius " +
                           FormatNumber(rho, 6) + (rho_is_bound ? ", bounded by σ_max" : "") +
                           ")" + Fix());
    }
    if (!sigma_settled) {
      Refuse(scenario, "monotonic, but σ_max(" + op + ") did not settle (Lanczos reached " +
                           FormatNumber(sigma, 6) + " < 1, a lower bound); require asymptotic, "
                           "or analyze fewer steps");
    }
    return;
  }
  if (rho_is_bound && !(rho < 1.0)) {
    Refuse(scenario, "asymptotic, but at p·m = " +
                         std::to_string(static_cast<long long>(scenario.steps()) *
                                        scenario.num_axes()) +
                         " (above " + std::to_string(kQFilteredSpectralRadiusSize) +
                         ") the spectral radius of " + op + " is only bounded, by σ_max = " +
                         FormatNumber(rho, 6) + " >= 1, which cannot show it below 1; "
                         "analyze fewer steps, or drop learning.require");
  }
}

}  // namespace dlc
