#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "dlc/study/study.h"
#include "dlc/analysis/lifted_analysis.h"
#include "dlc/analysis/sampled_linear_model.h"
#include "dlc/scenario/scenario.h"
#include "dlc/plants/plant.h"

namespace dlc {

/// One sample time of a Result-2 sweep: the coupled learning's convergence figures and how much
/// the discretization couples the axes' inputs.
struct SampleTimeSweepRow {
  double sample_time = 0.0;
  int steps = 0;
  double spectral_radius = 0.0;
  double max_singular_value = 0.0;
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

/// The sample times of the default sweep (paper Result 2, Figs. 6-13).
std::vector<double> DefaultSweepSampleTimes();

/// The largest |B(k)_{ji}| / |B(k)_{main(i), i}| over steps and over states j that belong to an
/// axis other than i: the input coupling the discretization introduces (paper Figs. 6-7: b12,
/// b22, b31, b41 against b21, b42). Assumes the states are grouped per axis in equal consecutive
/// blocks, as the robot's [r, ṙ, θ, θ̇]. Precondition: num_states() % num_axes() == 0.
double MaxCrossAxisCouplingRatio(const SampledLinearModel& model);

/// Re-analyzes `scenario` at each sample time (steps = round(duration / T)), resolving the
/// axes' C_iB_i anew at each T unless the scenario gives them.
/// Each T's analysis by ChooseLiftedMethod(method, its p, m).
std::vector<SampleTimeSweepRow> SweepSampleTimes(const Scenario& scenario,
                                                 const std::vector<double>& sample_times,
                                                 AnalyzeMethod method = AnalyzeMethod::kAuto);

/// `dlc analyze SCENARIO [--set ...] --out DIR [--method M]`: prints the lifted analysis and
/// the predicted transient and writes DIR/analysis.json; for sampled continuous plants also
/// plots B(k) and the eigenvalues of A(k) and runs the sample-time sweep. Throws ScenarioError
/// for a bad scenario.
void RunAnalyze(const std::string& scenario_path, const std::vector<std::string>& overrides,
                const std::string& out_dir, AnalyzeMethod method = AnalyzeMethod::kAuto);

}  // namespace dlc
