#include "dlc/study/study.h"

#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include "dlc/learning/axis_learner.h"
#include "dlc/learning/learning_law.h"
#include "dlc/analysis/matrix_free_lifted.h"
#include "dlc/common/text_format.h"
#include "dlc/study/learning_requirement.h"

namespace dlc {

void ResolveInputInfluences(Scenario& scenario, const Plant& plant) {
  bool all_known = true;
  for (const AxisSpec& axis : scenario.axes) all_known = all_known && axis.input_influence;
  if (all_known) return;  // linearizing a nonlinear plant is not free: skip it when unneeded

  // O(1) for the builtin plants: only B(0) is needed, not the linearization of all p steps.
  const Eigen::MatrixXd first_step = plant.FirstStepInfluence(scenario.learning.output);
  if (first_step.rows() != scenario.num_axes() || first_step.cols() != scenario.num_axes()) {
    throw ScenarioError(scenario.source + ": axes: the scenario has " +
                        std::to_string(scenario.num_axes()) + " axes but the plant has " +
                        std::to_string(first_step.rows()) + "; give one axis per plant input");
  }
  // What axis i alone would measure one step after a unit pulse on its own input.
  const Eigen::VectorXd influence = first_step.diagonal();
  for (int i = 0; i < scenario.num_axes(); ++i) {
    if (!scenario.axes[i].input_influence) scenario.axes[i].input_influence = influence(i);
  }
}

void ResolveLiftedPlants(Scenario& scenario, const Plant& plant) {
  std::vector<int> open;
  for (int i = 0; i < scenario.num_axes(); ++i) {
    const AxisSpec& axis = scenario.axes[i];
    if (AxisRule(scenario.learning, axis) == LearningRule::kNormOptimal && !axis.lifted_plant &&
        !axis.impulse_response && scenario.steps() <= kNormOptimalStepsMax) {
      open.push_back(i);
    }
  }
  if (open.empty()) return;  // linearizing a nonlinear plant is not free
  const SampledLinearModel model = plant.Linearize(scenario.learning.output);
  for (int i : open) {
    Eigen::MatrixXd block = LiftedPlant(DecoupledModel(model, i));
    // Toeplitz exactly (each column the first one shifted down) for a time-invariant axis:
    // then its first column is all an agent's file needs.
    bool toeplitz = true;
    for (Eigen::Index l = 1; l < block.cols() && toeplitz; ++l) {
      toeplitz = block.col(l).tail(block.rows() - l) == block.col(0).head(block.rows() - l);
    }
    if (toeplitz) {
      scenario.axes[i].impulse_response = block.col(0);
    } else {
      scenario.axes[i].lifted_plant = std::move(block);
    }
  }
}

AxisLearningOperator LearningOperatorOf(LearningLaw law) {
  // Shared by the two products, not copied (a rule-matrix law holds p×p doubles).
  const auto shared = std::make_shared<const LearningLaw>(std::move(law));
  AxisLearningOperator op;
  op.diagonal = shared->diagonal();
  op.causal = shared->causal();
  op.times = [shared](const Eigen::VectorXd& x) { return shared->Correction(x); };
  op.transpose_times = [shared](const Eigen::VectorXd& x) {
    return shared->TransposedCorrection(x);
  };
  return op;
}

std::vector<AxisLearningOperator> LearningOperators(const Scenario& scenario) {
  std::vector<AxisLearningOperator> operators;
  operators.reserve(scenario.num_axes());
  for (int i = 0; i < scenario.num_axes(); ++i) {
    operators.push_back(LearningOperatorOf(MakeLearningLaw(scenario, i)));
  }
  return operators;
}

LiftedAnalysis AnalyzeScenario(const Scenario& scenario, const Plant& plant,
                               LiftedMethod method) {
  return AnalyzeScenario(scenario, plant.Linearize(scenario.learning.output), method);
}

LiftedAnalysis AnalyzeScenario(const Scenario& scenario, const SampledLinearModel& model,
                               LiftedMethod method) {
  if (method == LiftedMethod::kMatrixFree) {
    return AnalyzeLiftedMatrixFree(model, LearningOperators(scenario));
  }
  std::vector<Eigen::MatrixXd> learning;
  learning.reserve(scenario.num_axes());
  for (int i = 0; i < scenario.num_axes(); ++i) {
    learning.push_back(MakeLearningLaw(scenario, i).matrix());
  }
  return AnalyzeLifted(model, learning);
}

namespace {

bool AllCausal(const Scenario& scenario) {
  for (int i = 0; i < scenario.num_axes(); ++i) {
    if (!MakeLearningLaw(scenario, i).causal()) return false;
  }
  return true;
}

std::string AxisKey(int axis, const std::string& field) {
  return "axes." + std::to_string(axis) + "." + field;
}

// What learning axis `axis` alone needs: |1 - C_iB_i φ| < 1, the gain between 0 and 2/C_iB_i.
LearningKey AxisLearningKey(const Scenario& scenario, int axis, double plant_influence) {
  const AxisSpec& spec = scenario.axes[axis];
  const std::string i = std::to_string(axis);
  const std::string cb = "C_" + i + "B_" + i;
  const std::string cb_is = cb + " = " + FormatNumber(plant_influence, 4) + " at the first step";
  const LearningRule rule = AxisRule(scenario.learning, spec);
  if (rule == LearningRule::kNormOptimal) {
    return {AxisKey(axis, "weight_r"),
            "raise " + AxisKey(axis, "weight_r") + " (smaller, slower steps) or give the plant's "
            "own P_" + i + " (leave " + AxisKey(axis, "impulse_response") + " and " +
            AxisKey(axis, "lifted_plant") + " out)"};
  }
  if (rule == LearningRule::kLead && spec.lead.value_or(0) > 0) {
    return {AxisKey(axis, "lead"),
            "choose a smaller " + AxisKey(axis, "lead") + " or a smaller gain (" + cb_is + ")"};
  }
  if (rule == LearningRule::kPd && spec.derivative_gain) {
    return {AxisKey(axis, "derivative_gain"),
            "make |1 - " + cb + " (gain + derivative_gain)| < 1 (" + cb_is + ")"};
  }
  if (rule == LearningRule::kMatrix) {
    return {AxisKey(axis, spec.learning_matrix ? "learning_matrix" : "learning_column"),
            "make |1 - " + cb + "(k) L_" + i + "(k,k)| < 1 at every step (" + cb_is + ")"};
  }
  if (spec.gain) {
    return {AxisKey(axis, "gain"),
            "choose " + AxisKey(axis, "gain") + " between 0 and 2/" + cb + " = " +
                FormatNumber(2.0 / plant_influence, 4) + " (" + cb_is + "), or leave it out for (1 - "
                "learning.eigenvalue)/" + cb};
  }
  if (spec.input_influence && *spec.input_influence != plant_influence) {
    return {AxisKey(axis, "input_influence"),
            "leave " + AxisKey(axis, "input_influence") + " out, or give the plant's (" + cb_is +
                ", not " + FormatNumber(*spec.input_influence, 4) + ")"};
  }
  return {"learning.eigenvalue", "choose an eigenvalue with |λ| < 1 (the gain is (1 - λ)/" + cb +
                                     ")"};
}

}  // namespace

LearningKeys LearningKeysOf(const Scenario& scenario, const Plant& plant) {
  const Eigen::VectorXd influence =
      plant.FirstStepInfluence(scenario.learning.output).diagonal();
  LearningKeys keys;
  for (int i = 0; i < scenario.num_axes(); ++i) {
    keys.axes.push_back(AxisLearningKey(scenario, i, influence(i)));
  }
  keys.coupling = scenario.plant.type == PlantSpec::Type::kCoupledLti
                      ? LearningKey{"plant.coupling", "weaken plant.coupling, or lower the gains"}
                      : LearningKey{"plant", "lower the gains (learning.eigenvalue nearer 1): "
                                             "the plant's inputs act on each other's outputs"};
  return keys;
}

LearningForecast ForecastStudy(const Scenario& scenario, const Plant& plant) {
  return ForecastLearning(plant.Linearize(scenario.learning.output), LearningOperators(scenario),
                          LearningKeysOf(scenario, plant));
}

PreparedStudy PrepareStudy(Scenario scenario, RefuseUnstable refuse, StudyForecast forecast) {
  std::unique_ptr<Plant> plant = MakePlant(scenario);
  const int m = scenario.num_axes();
  if (plant->num_axes() != m) {
    throw ScenarioError(scenario.source + ": axes: the scenario has " + std::to_string(m) +
                        " axes but the plant has " + std::to_string(plant->num_axes()) +
                        "; give one axis per plant input");
  }
  ResolveInputInfluences(scenario, *plant);
  ResolveLiftedPlants(scenario, *plant);

  PreparedStudy study{std::move(scenario), std::move(plant), std::nullopt};
  const Scenario& prepared = study.scenario;
  // The whole guard holds the divergence forecast (ForecastLearning() begins with it): the
  // refusal reads it from there rather than linearizing the plant twice.
  if (forecast == StudyForecast::kCompute) study.forecast = ForecastStudy(prepared, *study.plant);
  if (refuse == RefuseUnstable::kAsScenarioSays && prepared.learning.refuse_unstable) {
    LearningForecast divergence;
    if (study.forecast) {
      divergence = *study.forecast;
    } else if (!AllCausal(prepared)) {
      // A non-causal L_i (lead, norm_optimal): E's diagonal blocks no longer give ρ.
      divergence = ForecastStudy(prepared, *study.plant);
    } else {
      // Only the spectral radius is needed: E's diagonal blocks give it in O(p), no SVD.
      std::vector<Eigen::VectorXd> diagonals;
      for (int i = 0; i < m; ++i) diagonals.push_back(MakeLearningLaw(prepared, i).diagonal());
      divergence = ForecastDivergence(study.plant->Linearize(prepared.learning.output), diagonals,
                                      LearningKeysOf(prepared, *study.plant));
    }
    if (divergence.diverges()) {
      throw ScenarioError(prepared.source + ": " + divergence.divergence.key +
                          ": learning diverges (spectral radius " +
                          FormatNumber(divergence.spectral_radius) + " >= 1): " +
                          divergence.divergence_why + "; " + divergence.divergence.fix +
                          ", or set learning.refuse_unstable=false");
    }
  }
  if (refuse == RefuseUnstable::kAsScenarioSays) CheckLearningRequirement(prepared, *study.plant);
  return study;
}

RunRecord RunInProcessStudy(
    Scenario given,
    const std::function<void(const std::vector<AxisRepetitionReport>&)>& on_repetition,
    const std::function<void(const std::string&)>& on_note) {
  return RunPreparedStudy(PrepareStudy(std::move(given)), on_repetition, on_note);
}

RunRecord RunPreparedStudy(
    PreparedStudy study,
    const std::function<void(const std::vector<AxisRepetitionReport>&)>& on_repetition,
    const std::function<void(const std::string&)>& on_note) {
  const Scenario& scenario = study.scenario;
  Plant& plant = *study.plant;
  const int m = scenario.num_axes();

  std::vector<AxisLearner> learners;
  learners.reserve(m);
  for (int i = 0; i < m; ++i) learners.push_back(MakeAxisLearner(scenario, i));

  const int p = plant.steps();
  const OutputKind output = scenario.learning.output;
  RunRecord record;
  record.sample_time = scenario.sample_time;
  record.num_axes = m;
  record.axis_labels = scenario.axis_labels();

  Eigen::VectorXd input(m);
  // Each learner sees only its own joint's measurement, as its agent process would.
  auto record_outputs = [&](int k) {
    const std::vector<JointMeasurement> measured = plant.Measure();
    for (int i = 0; i < m; ++i) learners[i].RecordOutput(k, SelectOutput(measured[i], output));
  };

  // With saturation each learner learns from the input the plant applied (clipped), as an
  // agent does from its history.
  const bool saturates = plant.imperfections().saturates();
  Eigen::MatrixXd applied;
  if (saturates) applied.resize(m, p);

  for (int rep = 1; rep <= scenario.repetitions; ++rep) {
    plant.Reset(rep);
    for (int k = 0; k < p && record.stopped_by.empty(); ++k) {
      record_outputs(k);
      for (int i = 0; i < m; ++i) input(i) = learners[i].Input(k);
      try {
        plant.Step(input);
        if (saturates) applied.col(k) = plant.applied_input();
      } catch (const PlantFailure& failure) {
        // The repetition cannot be finished: the run ends with those done.
        record.stopped_by = "repetition " + std::to_string(rep) + ", sample " +
                            std::to_string(k) + ": " + failure.what();
      }
    }
    if (!record.stopped_by.empty()) break;
    record_outputs(p);
    if (saturates) {
      for (int i = 0; i < m; ++i) learners[i].RecordAppliedInput(applied.row(i).transpose());
    }

    std::vector<AxisRepetitionReport> reports;
    reports.reserve(m);
    bool within_tolerance = scenario.tolerance > 0.0;
    for (AxisLearner& learner : learners) {
      reports.push_back(learner.FinishRepetition());
      within_tolerance = within_tolerance && reports.back().max_abs_error < scenario.tolerance;
      if (learner.identified_last() && on_note) on_note(learner.IdentificationLine());
    }
    // A number past what a double holds ends the run before it is recorded: the repetitions
    // kept are all finite, which the CSVs' readers (dlc plot) require.
    record.stopped_by = NonFiniteIn(reports);
    if (!record.stopped_by.empty()) break;
    if (on_repetition) on_repetition(reports);
    record.stopped_by = LimitExceeded(reports, scenario.limits);
    for (int i = 0; i < m && record.stopped_by.empty(); ++i) {
      record.stopped_by = NonFiniteNextInput(rep, i, learners[i].memory().input);
    }
    record.repetitions.push_back(std::move(reports));
    if (within_tolerance || !record.stopped_by.empty()) break;
  }
  return record;
}

}  // namespace dlc
