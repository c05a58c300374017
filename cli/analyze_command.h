#pragma once

#include <string>
#include <vector>

#include "core/sampled_linear_model.h"
#include "core/scenario.h"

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

/// The sample times of the default sweep (paper Result 2, Figs. 6-13).
std::vector<double> DefaultSweepSampleTimes();

/// The largest |B(k)_{ji}| / |B(k)_{main(i), i}| over steps and over states j that belong to an
/// axis other than i: the input coupling the discretization introduces (paper Figs. 6-7: b12,
/// b22, b31, b41 against b21, b42). Assumes the states are grouped per axis in equal consecutive
/// blocks, as the robot's [r, ṙ, θ, θ̇]. Precondition: num_states() % num_axes() == 0.
double MaxCrossAxisCouplingRatio(const SampledLinearModel& model);

/// Re-analyzes `scenario` at each sample time (steps = round(duration / T)), resolving the
/// axes' C_iB_i anew at each T unless the scenario gives them.
std::vector<SampleTimeSweepRow> SweepSampleTimes(const Scenario& scenario,
                                                 const std::vector<double>& sample_times);

/// `dlc analyze SCENARIO [--set ...] --out DIR`: prints the lifted analysis and writes
/// DIR/analysis.json; for sampled continuous plants also plots B(k) and the eigenvalues of A(k)
/// and runs the sample-time sweep. Throws ScenarioError for a bad scenario.
void RunAnalyze(const std::string& scenario_path, const std::vector<std::string>& overrides,
                const std::string& out_dir);

}  // namespace dlc
