#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "dlc/analysis/lifted_analysis.h"
#include "dlc/analysis/q_filtered_lifted.h"
#include "dlc/analysis/sampled_linear_model.h"
#include "dlc/common/plot_format.h"
#include "dlc/plants/plant.h"
#include "dlc/plot/figure.h"
#include "dlc/scenario/scenario.h"
#include "dlc/study/study.h"

namespace dlc {

/// One sample time of a Result-2 sweep: the coupled learning's convergence figures and how much
/// the discretization couples the axes' inputs.
struct SampleTimeSweepRow {
  double sample_time = 0.0;         ///< T [s]
  int steps = 0;                    ///< p at that T: round(duration / T)
  double spectral_radius = 0.0;     ///< ρ(E) of the coupled learning
  double max_singular_value = 0.0;  ///< σ_max(E) of the coupled learning
  double max_coupling_ratio = 0.0;  ///< see MaxCrossAxisCouplingRatio
};

/// Which lifted analysis `dlc analyze` runs (its --method).
enum class AnalyzeMethod {
  kAuto,        ///< dense up to kDenseLiftedSizeMax, matrix-free beyond
  kDense,       ///< LiftedMethod::kDense whatever p (the cross-check; cubic in p)
  kMatrixFree,  ///< LiftedMethod::kMatrixFree whatever p
};

/// The largest lifted size p·m that kAuto analyzes densely: there the dense analysis takes
/// about 0.1 s (study_bench's BM_AnalyzeLifted/200, two axes) and its σ_max is a full SVD,
/// exact to rounding, with no iteration tolerance to state (the matrix-free path is faster even
/// there). Beyond it the dense O((pm)³) time and O((pm)²) memory grow quickly (3 min and
/// 931 MB at p = 2000 under load, scripts/bench_analyze_scale).
inline constexpr int kDenseLiftedSizeMax = 400;

/// The method `choice` gives a study of `steps` steps and `num_axes` axes.
LiftedMethod ChooseLiftedMethod(AnalyzeMethod choice, int steps, int num_axes);

/// The --method names: "auto", "dense", "matrix-free".
const char* ToString(AnalyzeMethod method);
/// "dense", "matrix-free": how analysis.json names the method used.
const char* ToString(LiftedMethod method);

/// The first repetition's tracking error e¹ of the study, lifted (entry k·m + i: axis i's
/// e(k+1)): repetition 1 run in process on the scenario's plant (nonlinear if it is).
/// Precondition: input influences resolved.
Eigen::VectorXd FirstRepetitionError(const Scenario& scenario);

/// The predicted ‖e^j‖₂ of repetitions j = 1 .. scenario.repetitions: e¹ from
/// FirstRepetitionError(), then e^{j+1} = E e^j with `analysis`'s dense E (kDense) or its
/// products (kMatrixFree, no p×p matrix). Precondition: `analysis` was computed by `method`
/// for this scenario and plant.
std::vector<double> PredictedTransient(const Scenario& scenario, const Plant& plant,
                                       const LiftedAnalysis& analysis, LiftedMethod method);
/// The same with the plant's sampled model given (kMatrixFree uses it; kDense, E, ignores it).
std::vector<double> PredictedTransient(const Scenario& scenario, const SampledLinearModel& model,
                                       const LiftedAnalysis& analysis, LiftedMethod method);

/// The sample times of the default sweep (paper Result 2, Figs. 6-13).
std::vector<double> DefaultSweepSampleTimes();

/// The largest |B(k)_{ji}| / |B(k)_{main(i), i}| over steps and over states j that belong to an
/// axis other than i: the input coupling the discretization introduces (paper Figs. 6-7: b12,
/// b22, b31, b41 against b21, b42). main(i) is column i's largest entry, whichever state it is
/// (CouplingRatios). Which axis a state belongs to is model.state_axis; a state of no axis (a
/// joint no axis drives, an activation) is not coupling between axes and is left out. Throws
/// std::invalid_argument when state_axis is empty and num_states() % num_axes() != 0.
double MaxCrossAxisCouplingRatio(const SampledLinearModel& model);

/// Re-analyzes `scenario` at each sample time (steps = round(duration / T)), resolving the
/// axes' C_iB_i anew at each T unless the scenario gives them.
/// Each T's analysis by ChooseLiftedMethod(method, its p, m).
std::vector<SampleTimeSweepRow> SweepSampleTimes(const Scenario& scenario,
                                                 const std::vector<double>& sample_times,
                                                 AnalyzeMethod method = AnalyzeMethod::kAuto);

/// What `dlc analyze` finds of a scenario (AnalyzeScenarioFile()): the lifted analysis, the
/// predicted transient and, for sampled continuous plants, B(k), the eigenvalues of A(k), the
/// input coupling and the sample-time sweep. A value: printing it (Summary()), storing it
/// (ToJson()) and drawing it (Figures()) compute nothing anew.
struct ScenarioAnalysis {
  std::string scenario;                ///< its name
  std::string source;                  ///< the scenario file as given
  std::vector<std::string> overrides;  ///< `--set key=value`, in order
  std::string title;                   ///< the plots' (StudyTitle())
  PlotFormat plot_format = PlotFormat::kSvg;  ///< the figures' files (plots.format)
  double sample_time = 0.0;  ///< T [s]
  int steps = 0;             ///< p
  int repetitions = 0;       ///< the scenario's repetitions, as many as predicted_error_norm
  int num_axes = 0;          ///< m
  LearningRule rule = LearningRule::kIntegral;  ///< learning.rule
  OutputKind output = OutputKind::kPosition;    ///< learning.output
  LiftedMethod method = LiftedMethod::kDense;   ///< the lifted analysis used
  std::vector<double> input_influence;  ///< C_iB_i per axis, as resolved
  LiftedAnalysis lifted;  ///< the lifted analysis (P, L, E empty from kMatrixFree)
  std::vector<double> predicted_error_norm;  ///< PredictedTransient()
  /// With Q-filters (any axes.N.q_filter): ρ and σ_max of Q(I − L P), the map of learning on
  /// the inputs (AnalyzeQFiltered), and ‖e^j‖₂ predicted under it (PredictedQFilteredErrorNorms
  /// from the simulated u¹, e¹; the last is near the error learning converges to, e_∞ ≠ 0).
  std::optional<QFilteredAnalysis> q_filtered;
  std::vector<double> q_filtered_error_norm;  ///< empty without Q-filters

  /// The rest only for a plant sampled from a continuous one (PlantType::sampled_continuous).
  bool sampled_continuous = false;
  std::vector<Eigen::MatrixXd> input_matrix;  ///< B(k), k = 0 .. p-1
  Eigen::MatrixXcd step_eigenvalues;          ///< StepEigenvalues(): rows k
  double max_coupling_ratio = 0.0;            ///< MaxCrossAxisCouplingRatio()
  std::vector<SampleTimeSweepRow> sweep;      ///< at DefaultSweepSampleTimes()

  /// analysis.json's text: every figure above (the eigenvalues of each A(k) ordered by real
  /// part, then imaginary part), indented by 2, with a final newline.
  std::string ToJson() const;
  /// What `dlc analyze` prints: the scenario, each axis's figures, the coupled ones, the
  /// predicted transient and, for a sampled continuous plant, the coupling and the sweep.
  std::string Summary() const;
  /// B(k) against k and the eigenvalues of A(k) against k (followed by continuity), for a
  /// sampled continuous plant (none otherwise), with their files' stems in FigureStems().
  std::vector<Figure> Figures() const;
  /// The stems of Figures()'s files: "input_matrix", "step_eigenvalues".
  std::vector<std::string> FigureStems() const;
};

/// Analyzes `loaded` (as LoadScenario() gave it from `source` with `overrides`) by `method`:
/// the study prepared without refusing divergence (the analysis reports it). Throws
/// ScenarioError for a bad scenario.
ScenarioAnalysis AnalyzeScenarioFile(const Scenario& loaded, const std::string& source,
                                     const std::vector<std::string>& overrides,
                                     AnalyzeMethod method = AnalyzeMethod::kAuto);

}  // namespace dlc
