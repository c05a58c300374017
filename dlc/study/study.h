#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dlc/learning/learning_law.h"
#include "dlc/records/run_record.h"
#include "dlc/analysis/learning_forecast.h"
#include "dlc/analysis/lifted_analysis.h"
#include "dlc/analysis/lifted_operator.h"
#include "dlc/scenario/scenario.h"
#include "dlc/plants/plant.h"

namespace dlc {

/// Fills every axis's input_influence that the scenario leaves open with the i-th diagonal
/// entry of C·B(0) of the plant's sampled (linearized) model (paper-spec §2). An identifying
/// axis (identify_input_influence) gets it too, for the analysis and the forecast: the value its
/// identification is to find; its learner is never given it (AxisConfigOf).
void ResolveInputInfluences(Scenario& scenario, const Plant& plant);

/// How the lifted analysis is computed; both give the same figures (tests compare them).
enum class LiftedMethod {
  kDense,       ///< the lifted matrices (AnalyzeLifted): O((pm)³) time, O((pm)²) memory
  kMatrixFree,  ///< their products (AnalyzeLiftedMatrixFree): O(p) memory, σ_max to 1e-10
};

/// A learning law as the operator the matrix-free analysis uses: the law's own O(p) products
/// (LearningLaw::Correction, TransposedCorrection) and diagonal, no p×p matrix.
AxisLearningOperator LearningOperatorOf(LearningLaw law);

/// LearningOperatorOf every axis's law. Precondition: input influences resolved.
std::vector<AxisLearningOperator> LearningOperators(const Scenario& scenario);

/// The lifted analysis of a scenario: its plant's sampled model and its axes' learning laws.
/// Precondition: input influences resolved.
LiftedAnalysis AnalyzeScenario(const Scenario& scenario, const Plant& plant,
                               LiftedMethod method = LiftedMethod::kDense);
/// The same from the plant's sampled model `model` (plant.Linearize(scenario.learning.output)),
/// for a caller that needs the model too: a MuJoCo plant's linearization is costly.
LiftedAnalysis AnalyzeScenario(const Scenario& scenario, const SampledLinearModel& model,
                               LiftedMethod method = LiftedMethod::kDense);

/// The scenario keys a forecast blames (LearningKeys): per axis the key that sets its L_i (its
/// learning_matrix or learning_column, its gain, an input_influence unlike the plant's C_iB_i,
/// else learning.eigenvalue), and plant.coupling (coupled_lti) or plant for the coupling, each
/// with its fix. Precondition: input influences resolved.
LearningKeys LearningKeysOf(const Scenario& scenario, const Plant& plant);

/// The guard printed before a run: ForecastLearning of the scenario's sampled model and its
/// axes' learning laws, matrix-free (O(p) per product). Precondition: input influences resolved.
LearningForecast ForecastStudy(const Scenario& scenario, const Plant& plant);

/// A scenario made ready to run or analyze: its plant, every axis's input influence C_iB_i
/// that the scenario leaves open resolved from that plant, and the guard when asked for.
struct PreparedStudy {
  Scenario scenario;             ///< the given scenario, input influences resolved
  std::unique_ptr<Plant> plant;  ///< never null
  /// ForecastStudy() of the scenario and plant, when PrepareStudy() was asked for it
  /// (StudyForecast::kCompute): the plant is linearized once for it and the refusal both.
  std::optional<LearningForecast> forecast;
};

/// Whether PrepareStudy() computes the guard (ForecastStudy()) and returns it.
enum class StudyForecast {
  kSkip,     ///< no forecast (a refusal computes only the spectral radius, in O(p))
  kCompute,  ///< PreparedStudy::forecast, for the runs that print it (simulate, launch, split)
};

/// Whether PrepareStudy() applies the scenario's learning.refuse_unstable and learning.require.
enum class RefuseUnstable {
  /// refuse when learning.refuse_unstable is set and learning diverges, and when the analysis
  /// does not show what learning.require asks (CheckLearningRequirement)
  kAsScenarioSays,
  kNever,           ///< e.g. for the analysis itself, which reports the divergence
};

/// Makes the scenario's plant, checks that it has one axis per scenario axis, resolves the open
/// input influences (ResolveInputInfluences()), computes the forecast as `forecast` says and,
/// as `refuse` says, refuses diverging learning. Throws ScenarioError naming the scenario, the
/// key and the fix when the axis count differs or learning diverges (spectral radius of the
/// lifted E >= 1, from E's diagonal blocks in O(p)) and is refused; the latter names the key
/// that causes it (ForecastDivergence); and, as `refuse` says, when the analysis does not show
/// what learning.require asks (CheckLearningRequirement). The plant is linearized at most once
/// for the divergence (learning.require linearizes it again).
PreparedStudy PrepareStudy(Scenario scenario,
                           RefuseUnstable refuse = RefuseUnstable::kAsScenarioSays,
                           StudyForecast forecast = StudyForecast::kSkip);

/// Runs the whole study in one process: for each repetition, reset the plant, step it with
/// every learner's input, feed each learner its own axis's output, finish the repetition.
/// Calls `on_repetition` after each repetition (progress). Stops early at scenario.tolerance,
/// after the first repetition beyond scenario.limits or whose learned input is not finite, and
/// before recording one whose report holds a number that is not finite (NonFiniteIn), and at
/// a repetition the plant cannot finish (PlantFailure: its simulation went unstable); the
/// record's stopped_by says why. Calls `on_note` with each line a learner has to say: an
/// identifying axis's C_iB_i and the gain derived from it (AxisLearner::IdentificationLine()),
/// after the repetition that identified it, before that repetition's on_repetition.
/// Throws ScenarioError when learning.refuse_unstable is set and the analysis diverges.
RunRecord RunInProcessStudy(
    Scenario scenario,
    const std::function<void(const std::vector<AxisRepetitionReport>&)>& on_repetition = {},
    const std::function<void(const std::string&)>& on_note = {});

/// RunInProcessStudy() of a study already prepared (PrepareStudy()), e.g. one whose plant a
/// caller has already used for the forecast: the plant is made and linearized once.
RunRecord RunPreparedStudy(
    PreparedStudy study,
    const std::function<void(const std::vector<AxisRepetitionReport>&)>& on_repetition = {},
    const std::function<void(const std::string&)>& on_note = {});

}  // namespace dlc
