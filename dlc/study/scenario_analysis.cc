#include "dlc/study/scenario_analysis.h"

#include <algorithm>
#include <complex>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "dlc/analysis/eigenvalue_tracks.h"
#include "dlc/analysis/matrix_free_lifted.h"
#include "dlc/common/tracking_error.h"
#include "dlc/learning/axis_learner.h"
#include "dlc/records/run_record.h"
#include "dlc/scenario/plant_types.h"
#include "dlc/scenario/process_config.h"
#include "dlc/study/learning_requirement.h"

namespace dlc {
namespace {

using nlohmann::json;

std::vector<double> ToStd(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

json MatrixJson(const Eigen::MatrixXd& matrix) {
  json rows = json::array();
  for (int r = 0; r < matrix.rows(); ++r) rows.push_back(ToStd(matrix.row(r).transpose()));
  return rows;
}

// Eigenvalues of one A(k), ordered by real part then imaginary part: analysis.json's order
// (the plot follows them by continuity instead, FollowEigenvalues()).
std::vector<std::complex<double>> SortedEigenvalues(const Eigen::MatrixXcd& per_step, int k) {
  std::vector<std::complex<double>> values(per_step.cols());
  for (int c = 0; c < per_step.cols(); ++c) values[c] = per_step(k, c);
  std::sort(values.begin(), values.end(), [](const auto& a, const auto& b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return values;
}

std::string Fixed(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

// B(k) entries against k (paper Figs. 6-7).
Figure InputMatrixFigure(const std::vector<Eigen::MatrixXd>& B, const std::string& title) {
  const int n = B.empty() ? 0 : static_cast<int>(B.front().rows());
  const int m = B.empty() ? 0 : static_cast<int>(B.front().cols());
  PlotPanel panel;
  panel.x_label = "time step k";
  panel.y_label = "B(k)[state, input]";
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < m; ++i) {
      PlotSeries series{"B[" + std::to_string(j) + "," + std::to_string(i) + "]", {}, {}};
      for (int k = 0; k < static_cast<int>(B.size()); ++k) {
        series.x.push_back(k);
        series.y.push_back(B[k](j, i));
      }
      panel.series.push_back(std::move(series));
    }
  }
  Figure figure;
  figure.title = title + ": entries of B(k)";
  figure.panels.push_back(std::move(panel));
  return figure;
}

// Eigenvalues of A(k) against k (paper Figs. 8-9): real parts above, imaginary parts below,
// each line one eigenvalue followed by continuity (a sorted order would swap lines where a
// complex pair's or two crossing eigenvalues' order changes).
Figure StepEigenvaluesFigure(const Eigen::MatrixXcd& per_step, const std::string& title) {
  const Eigen::MatrixXcd eigenvalues = FollowEigenvalues(per_step);
  const int n = static_cast<int>(eigenvalues.cols());
  Figure figure;
  figure.title = title + ": eigenvalues of A(k)";
  figure.height = 700;
  for (int part = 0; part < 2; ++part) {
    PlotPanel panel;
    panel.y_label = part == 0 ? "Re" : "Im";
    if (part == 1) panel.x_label = "time step k";
    for (int c = 0; c < n; ++c) panel.series.push_back({"λ" + std::to_string(c), {}, {}});
    for (int k = 0; k < eigenvalues.rows(); ++k) {
      for (int c = 0; c < n; ++c) {
        panel.series[c].x.push_back(k);
        panel.series[c].y.push_back(part == 0 ? eigenvalues(k, c).real()
                                              : eigenvalues(k, c).imag());
      }
    }
    figure.panels.push_back(std::move(panel));
  }
  return figure;
}

// A predicted transient in one phrase: its first repetition, its peak and its last.
// Precondition: `norms` is not empty.
std::string TransientSummary(const std::vector<double>& norms) {
  const auto peak = std::max_element(norms.begin(), norms.end());
  return "rep 1 " + Fixed("%.6g", norms.front()) + ", peak " + Fixed("%.6g", *peak) +
         " at rep " + std::to_string((peak - norms.begin()) + 1) + ", rep " +
         std::to_string(norms.size()) + " " + Fixed("%.6g", norms.back());
}

}  // namespace

LiftedMethod ChooseLiftedMethod(AnalyzeMethod choice, int steps, int num_axes) {
  switch (choice) {
    case AnalyzeMethod::kDense:
      return LiftedMethod::kDense;
    case AnalyzeMethod::kMatrixFree:
      return LiftedMethod::kMatrixFree;
    case AnalyzeMethod::kAuto:
      break;
  }
  const long lifted_size = static_cast<long>(steps) * num_axes;
  return lifted_size <= kDenseLiftedSizeMax ? LiftedMethod::kDense : LiftedMethod::kMatrixFree;
}

const char* ToString(AnalyzeMethod method) {
  switch (method) {
    case AnalyzeMethod::kDense:
      return "dense";
    case AnalyzeMethod::kMatrixFree:
      return "matrix-free";
    case AnalyzeMethod::kAuto:
      break;
  }
  return "auto";
}

const char* ToString(LiftedMethod method) {
  return method == LiftedMethod::kDense ? "dense" : "matrix-free";
}

Eigen::VectorXd FirstRepetitionError(const Scenario& scenario) {
  Scenario first = scenario;
  first.repetitions = 1;
  first.learning.refuse_unstable = false;  // the analysis reports a divergence
  const RunRecord record = RunInProcessStudy(std::move(first));
  const std::vector<AxisRepetitionReport>& reports = record.repetitions.at(0);
  const int m = static_cast<int>(reports.size());
  const int p = scenario.steps();
  Eigen::VectorXd lifted(static_cast<Eigen::Index>(p) * m);
  for (int i = 0; i < m; ++i) {
    lifted(Eigen::seqN(i, p, m)) = TrackingError(reports[i].desired, reports[i].output);
  }
  return lifted;
}

std::vector<double> PredictedTransient(const Scenario& scenario, const Plant& plant,
                                       const LiftedAnalysis& analysis, LiftedMethod method) {
  return PredictedTransient(scenario,
                            method == LiftedMethod::kMatrixFree
                                ? plant.Linearize(scenario.learning.output)
                                : SampledLinearModel(),
                            analysis, method);
}

std::vector<double> PredictedTransient(const Scenario& scenario, const SampledLinearModel& model,
                                       const LiftedAnalysis& analysis, LiftedMethod method) {
  const Eigen::VectorXd first = FirstRepetitionError(scenario);
  if (method == LiftedMethod::kDense) {
    const Eigen::MatrixXd& E = analysis.E;
    return PredictedErrorNorms([&E](const Eigen::VectorXd& e) -> Eigen::VectorXd { return E * e; },
                               first, scenario.repetitions);
  }
  const LiftedErrorOperator E(model, LearningOperators(scenario));
  return PredictedErrorNorms([&E](const Eigen::VectorXd& e) { return E.Times(e); }, first,
                             scenario.repetitions);
}

std::vector<double> DefaultSweepSampleTimes() { return {0.1, 0.05, 0.04, 0.025, 0.02, 0.01}; }

double MaxCrossAxisCouplingRatio(const SampledLinearModel& model) {
  const int n = model.num_states(), m = model.num_axes();
  std::vector<int> state_axis = model.state_axis;
  if (state_axis.empty()) {
    if (m == 0 || n % m != 0) {
      throw std::invalid_argument("MaxCrossAxisCouplingRatio: " + std::to_string(n) +
                                  " states do not split evenly over " + std::to_string(m) +
                                  " axes and the model does not say which axis each is");
    }
    for (int j = 0; j < n; ++j) state_axis.push_back(j / (n / m));
  }
  const Eigen::MatrixXd ratios = CouplingRatios(model);  // validates the model
  double largest = 0.0;
  for (int j = 0; j < n; ++j) {
    // The axis's own states are not coupling, nor are states of no axis.
    if (state_axis[j] < 0) continue;
    for (int i = 0; i < m; ++i) {
      if (state_axis[j] == i) continue;
      largest = std::max(largest, ratios.col(j * m + i).cwiseAbs().maxCoeff());
    }
  }
  return largest;
}

std::vector<SampleTimeSweepRow> SweepSampleTimes(const Scenario& scenario,
                                                 const std::vector<double>& sample_times,
                                                 AnalyzeMethod method) {
  std::vector<SampleTimeSweepRow> rows;
  for (double sample_time : sample_times) {
    Scenario sampled = scenario;
    sampled.sample_time = sample_time;
    const PreparedStudy study = PrepareStudy(std::move(sampled), RefuseUnstable::kNever);
    const Scenario& at_t = study.scenario;
    const std::unique_ptr<Plant>& plant = study.plant;
    // Linearized once: a MuJoCo plant's linearization is costly.
    const SampledLinearModel model = plant->Linearize(at_t.learning.output);
    const LiftedAnalysis analysis = AnalyzeScenario(
        at_t, model, ChooseLiftedMethod(method, at_t.steps(), at_t.num_axes()));
    SampleTimeSweepRow row;
    row.sample_time = sample_time;
    row.steps = at_t.steps();
    row.spectral_radius = analysis.spectral_radius;
    row.max_singular_value = analysis.max_singular_value;
    row.max_coupling_ratio = MaxCrossAxisCouplingRatio(model);
    rows.push_back(row);
  }
  return rows;
}

ScenarioAnalysis AnalyzeScenarioFile(const Scenario& loaded, const std::string& source,
                                     const std::vector<std::string>& overrides,
                                     AnalyzeMethod method_choice) {
  // The analysis reports a divergence rather than refusing it.
  const PreparedStudy study = PrepareStudy(loaded, RefuseUnstable::kNever);
  const Scenario& scenario = study.scenario;
  const std::unique_ptr<Plant>& plant = study.plant;
  ScenarioAnalysis report;
  report.scenario = scenario.name;
  report.source = source;
  report.overrides = overrides;
  report.title = StudyTitle(scenario.name, overrides);
  report.plot_format = loaded.plot_format;
  report.sample_time = scenario.sample_time;
  report.steps = scenario.steps();
  report.repetitions = scenario.repetitions;
  report.num_axes = scenario.num_axes();
  report.rule = scenario.learning.rule;
  report.output = scenario.learning.output;
  report.method = ChooseLiftedMethod(method_choice, scenario.steps(), scenario.num_axes());
  for (const AxisSpec& axis : scenario.axes) {
    report.input_influence.push_back(axis.input_influence.value_or(0.0));
    report.axis_rule.push_back(AxisRule(scenario.learning, axis));
  }
  // Linearized once for all that follows: a MuJoCo plant's linearization is costly.
  const SampledLinearModel model = plant->Linearize(scenario.learning.output);
  report.lifted = AnalyzeScenario(scenario, model, report.method);
  report.predicted_error_norm = PredictedTransient(scenario, model, report.lifted, report.method);
  if (HasQFilter(scenario)) {
    const QFilteredInputOperator q_filtered(model, LearningOperators(scenario),
                                            LiftedQFilterOf(scenario));
    report.q_filtered = AnalyzeQFiltered(q_filtered);
    const int p = scenario.steps(), m = scenario.num_axes();
    Eigen::VectorXd first_input(static_cast<Eigen::Index>(p) * m);
    for (int i = 0; i < m; ++i) {
      const AxisLearner learner = MakeAxisLearner(scenario, i);
      for (int k = 0; k < p; ++k) {
        first_input(static_cast<Eigen::Index>(k) * m + i) = learner.Input(k);
      }
    }
    report.q_filtered_error_norm = PredictedQFilteredErrorNorms(
        q_filtered, first_input, FirstRepetitionError(scenario), scenario.repetitions);
  }
  report.sampled_continuous = PlantTypeOf(scenario.plant).sampled_continuous;
  if (report.sampled_continuous) {
    report.input_matrix = model.B;
    report.step_eigenvalues = StepEigenvalues(model);
    report.max_coupling_ratio = MaxCrossAxisCouplingRatio(model);
    report.sweep = SweepSampleTimes(loaded, DefaultSweepSampleTimes(), method_choice);
  }
  return report;
}

std::string ScenarioAnalysis::ToJson() const {
  json out;
  out["scenario"] = scenario;
  out["source"] = source;
  out["overrides"] = overrides;
  out["sample_time"] = sample_time;
  out["steps"] = steps;
  out["repetitions"] = repetitions;
  out["num_axes"] = num_axes;
  out["rule"] = ToString(rule);
  out["output"] = ToString(output);
  out["method"] = ToString(method);
  json influences = json::array(), gains = json::array(), axes = json::array();
  for (int i = 0; i < num_axes; ++i) {
    const AxisAnalysis& axis = lifted.axes[i];
    influences.push_back(input_influence[i]);
    gains.push_back(axis.gain);
    axes.push_back({{"axis", i},
                    {"input_influence", input_influence[i]},
                    {"gain", axis.gain},
                    {"spectral_radius", axis.spectral_radius},
                    {"max_singular_value", axis.max_singular_value},
                    {"max_singular_value_bound", axis.max_singular_value_bound},
                    {"decoupled_condition", ToStd(axis.condition)},
                    {"decoupled_condition_max", axis.condition.maxCoeff()}});
    if (axis_rule[i] != rule) axes.back()["rule"] = ToString(axis_rule[i]);
  }
  out["input_influence"] = influences;
  out["gain"] = gains;
  out["axes"] = axes;
  out["spectral_radius"] = lifted.spectral_radius;
  out["max_singular_value"] = lifted.max_singular_value;
  out["max_singular_value_bound"] = lifted.max_singular_value_bound;
  out["predicted_error_norm"] = predicted_error_norm;
  if (q_filtered) {
    out["q_filtered"] = {{"spectral_radius", q_filtered->spectral_radius},
                         {"spectral_radius_is_bound", q_filtered->spectral_radius_is_bound},
                         {"max_singular_value", q_filtered->max_singular_value},
                         {"max_singular_value_bound", q_filtered->max_singular_value_bound},
                         {"predicted_error_norm", q_filtered_error_norm}};
  }
  out["decoupled_condition_max"] = lifted.decoupled_condition_max;
  out["coupled_condition_max"] = lifted.coupled_condition_max;
  out["coupled_condition"] = ToStd(lifted.coupled_condition);
  if (sampled_continuous) {
    json B = json::array(), eigenvalues = json::array();
    for (int k = 0; k < static_cast<int>(input_matrix.size()); ++k) {
      B.push_back(MatrixJson(input_matrix[k]));
      json values = json::array();
      for (const auto& value : SortedEigenvalues(step_eigenvalues, k)) {
        values.push_back({{"re", value.real()}, {"im", value.imag()}});
      }
      eigenvalues.push_back(values);
    }
    out["input_matrix"] = B;
    out["step_eigenvalues"] = eigenvalues;
    out["max_coupling_ratio"] = max_coupling_ratio;
    json rows = json::array();
    for (const SampleTimeSweepRow& row : sweep) {
      rows.push_back({{"sample_time", row.sample_time},
                      {"steps", row.steps},
                      {"spectral_radius", row.spectral_radius},
                      {"max_singular_value", row.max_singular_value},
                      {"max_coupling_ratio", row.max_coupling_ratio}});
    }
    out["sample_time_sweep"] = rows;
  }
  return out.dump(2) + "\n";
}

std::string ScenarioAnalysis::Summary() const {
  std::ostringstream out;
  out << "scenario " << scenario << " (" << source << "): " << num_axes << " axes, T = "
      << sample_time << " s, p = " << steps << ", rule " << ToString(rule) << ", output "
      << ToString(output) << ", " << ToString(method) << " lifted analysis\n";
  for (int i = 0; i < num_axes; ++i) {
    const AxisAnalysis& axis = lifted.axes[i];
    out << "axis " << i << ": "
        << (axis_rule[i] != rule ? "rule " + ToString(axis_rule[i]) + ", " : std::string())
        << "C_iB_i = " << Fixed("%.6g", input_influence[i])
        << ", gain phi = " << Fixed("%.6g", axis.gain)
        << ", decoupled: spectral radius " << Fixed("%.6g", axis.spectral_radius)
        << ", max singular value " << Fixed("%.6g", axis.max_singular_value)
        << ", condition (17) max " << Fixed("%.6g", axis.condition.maxCoeff()) << "\n";
  }
  out << "coupled:  spectral radius of E       " << Fixed("%.6g", lifted.spectral_radius)
      << (lifted.spectral_radius < 1.0 ? "  (< 1: learning converges)"
                                       : "  (>= 1: learning diverges)")
      << "\n          max singular value of E  " << Fixed("%.6g", lifted.max_singular_value)
      << (lifted.max_singular_value < 1.0 ? "  (< 1: |e| falls monotonically)" : "")
      << "\n          decoupled condition (17) max "
      << Fixed("%.6g", lifted.decoupled_condition_max)
      << "\n          coupled condition (21) max   "
      << Fixed("%.6g", lifted.coupled_condition_max) << "\n";
  const std::vector<double>& transient = predicted_error_norm;
  if (!transient.empty()) {
    out << "predicted |e|_2 (e^{j+1} = E e^j from the simulated e^1): "
        << TransientSummary(transient) << "\n";
  }
  if (q_filtered) {
    const QFilteredAnalysis& q = *q_filtered;
    out << "with the Q-filters, on the inputs: spectral radius of Q(I - LP) "
        << (q.spectral_radius_is_bound ? "<= " : "") << Fixed("%.6g", q.spectral_radius)
        << (q.spectral_radius < 1.0 ? "  (< 1: learning converges, to an error e_inf != 0)"
                                    : (q.spectral_radius_is_bound ? "  (a bound: σ_max)"
                                                                  : "  (>= 1: learning diverges)"))
        << "\n          max singular value of Q(I - LP)  " << Fixed("%.6g", q.max_singular_value)
        << (q.max_singular_value < 1.0 ? "  (< 1: monotonic in the 2-norm, |u - u_inf| falls)"
                                       : "")
        << "\n";
    const std::vector<double>& norms = q_filtered_error_norm;
    if (!norms.empty()) {
      out << "predicted |e|_2 with the Q-filters (u^{j+1} = Q(u^j + L e^j)): "
          << TransientSummary(norms) << "\n";
    }
  }
  if (sampled_continuous) {
    out << "input coupling: max |B(k) cross-axis| / |B(k) main| = "
        << Fixed("%.6g", max_coupling_ratio) << "\n";
    out << "sample-time sweep (Result 2):\n"
        << "       T     p  spectral radius  max singular value  max coupling ratio\n";
    for (const SampleTimeSweepRow& row : sweep) {
      char line[128];
      std::snprintf(line, sizeof(line), "  %6.3f  %4d  %15.6g  %18.6g  %18.6g\n",
                    row.sample_time, row.steps, row.spectral_radius, row.max_singular_value,
                    row.max_coupling_ratio);
      out << line;
    }
  }
  return out.str();
}

std::vector<Figure> ScenarioAnalysis::Figures() const {
  if (!sampled_continuous) return {};
  return {InputMatrixFigure(input_matrix, title), StepEigenvaluesFigure(step_eigenvalues, title)};
}

std::vector<std::string> ScenarioAnalysis::FigureStems() const {
  if (!sampled_continuous) return {};
  return {"input_matrix", "step_eigenvalues"};
}

}  // namespace dlc
