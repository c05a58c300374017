// The laws pd, lead and norm_optimal in a study: what the lifted analysis predicts of them
// (dense and matrix-free alike) is what a simulated run does, converging where ρ < 1 and
// running away where ρ > 1; and a norm-optimal axis gets its own P_i from the plant.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/analysis/lifted_analysis.h"
#include "dlc/analysis/lifted_operator.h"
#include "dlc/common/tracking_error.h"
#include "dlc/study/scenario_analysis.h"
#include "dlc/study/study.h"

namespace dlc {
namespace {

const std::string kExample1 = std::string(DLC_SOURCE_DIR) + "/scenarios/example1.yaml";
const std::string kExample2 = std::string(DLC_SOURCE_DIR) + "/scenarios/example2.yaml";

// ‖e^j‖₂ over every axis, repetition by repetition, of a simulated run.
std::vector<double> SimulatedErrorNorms(const RunRecord& record) {
  std::vector<double> norms;
  for (const std::vector<AxisRepetitionReport>& rep : record.repetitions) {
    double squared = 0.0;
    for (const AxisRepetitionReport& axis : rep) {
      squared += TrackingError(axis.desired, axis.output).squaredNorm();
    }
    norms.push_back(std::sqrt(squared));
  }
  return norms;
}

struct Outcome {
  ScenarioAnalysis dense, free;
  std::vector<double> simulated;
};

Outcome Study(const std::string& file, const std::vector<std::string>& overrides) {
  Outcome outcome{
      AnalyzeScenarioFile(LoadScenario(file, overrides), file, overrides, AnalyzeMethod::kDense),
      AnalyzeScenarioFile(LoadScenario(file, overrides), file, overrides,
                          AnalyzeMethod::kMatrixFree),
      SimulatedErrorNorms(RunInProcessStudy(LoadScenario(file, overrides)))};
  return outcome;
}

// The analysis's predicted transient is the simulated one (a linear plant: E is exact), and both
// methods give the same figures.
void ExpectPredictionIsTheRun(const Outcome& o, const std::string& name) {
  EXPECT_NEAR(o.free.lifted.spectral_radius, o.dense.lifted.spectral_radius, 1e-9) << name;
  EXPECT_NEAR(o.free.lifted.max_singular_value, o.dense.lifted.max_singular_value,
              1e-8 * o.dense.lifted.max_singular_value)
      << name;
  ASSERT_EQ(o.simulated.size(), o.dense.predicted_error_norm.size()) << name;
  for (size_t j = 0; j < o.simulated.size(); ++j) {
    const double scale = std::max(1.0, o.simulated[j]);
    EXPECT_NEAR(o.dense.predicted_error_norm[j], o.simulated[j], 1e-8 * scale) << name << " " << j;
    EXPECT_NEAR(o.free.predicted_error_norm[j], o.simulated[j], 1e-8 * scale) << name << " " << j;
  }
}

TEST(LearningLawsStudy, PdConvergesWherePredictedAndRunsAwayWherePredicted) {
  // γp = 0.34/C_iB_i and γd = 0.3/C_iB_i: |1 − C_iB_i (γp + γd)| = 0.36 on every step.
  const Outcome converging = Study(kExample1, {"repetitions=30", "learning.rule=pd",
                                               "axes.0.derivative_gain=3.03",
                                               "axes.1.derivative_gain=3.9"});
  ExpectPredictionIsTheRun(converging, "pd converging");
  EXPECT_LT(converging.dense.lifted.spectral_radius, 1.0);
  EXPECT_LT(converging.simulated.back(), 1e-6 * converging.simulated.front());

  // γd = 25 on axis 0: |1 − 0.099 (3.43 + 25)| = 1.8.
  const Outcome diverging =
      Study(kExample1, {"repetitions=15", "learning.rule=pd", "axes.0.derivative_gain=25"});
  ExpectPredictionIsTheRun(diverging, "pd diverging");
  EXPECT_GT(diverging.dense.lifted.spectral_radius, 1.7);
  EXPECT_GT(diverging.simulated.back(), 1e3 * diverging.simulated.front());
}

TEST(LearningLawsStudy, NormOptimalConvergesMonotonicallyAsPredicted) {
  // Each axis decoupled: E_i = r (q P_i P_iᵀ + r I)⁻¹, symmetric with eigenvalues in (0, 1).
  const Outcome o = Study(kExample1, {"repetitions=20", "plant.coupling=0",
                                      "learning.rule=norm_optimal", "axes.0.weight_r=0.001",
                                      "axes.1.weight_r=0.001"});
  ExpectPredictionIsTheRun(o, "norm_optimal");
  for (const AxisAnalysis& axis : o.dense.lifted.axes) {
    EXPECT_LT(axis.max_singular_value, 1.0);
    EXPECT_NEAR(axis.spectral_radius, axis.max_singular_value, 1e-9);  // E_i symmetric
  }
  EXPECT_LT(o.dense.lifted.max_singular_value, 1.0);
  for (size_t j = 1; j < o.simulated.size(); ++j) {
    EXPECT_LT(o.simulated[j], o.simulated[j - 1]) << "monotonic, repetition " << j + 1;
  }
  EXPECT_LT(o.simulated.back(), 1e-2 * o.simulated.front());
}

TEST(LearningLawsStudy, EachAxisItsOwnLawUnderStrongCoupling) {
  // a = 5: axis 0 pd, axis 1 norm-optimal, the coupled E as predicted.
  const Outcome o = Study(kExample1, {"repetitions=25", "plant.coupling=5", "axes.0.rule=pd",
                                      "axes.0.derivative_gain=0.4", "axes.1.rule=norm_optimal",
                                      "axes.1.weight_r=0.001"});
  ExpectPredictionIsTheRun(o, "pd + norm_optimal");
  EXPECT_EQ(o.dense.axis_rule, (std::vector<LearningRule>{LearningRule::kPd,
                                                          LearningRule::kNormOptimal}));
  EXPECT_NE(o.dense.Summary().find("axis 1: rule norm_optimal, "), std::string::npos);
  EXPECT_NE(o.dense.ToJson().find("\"rule\": \"pd\""), std::string::npos);
  EXPECT_LT(o.dense.lifted.spectral_radius, 1.0);
  EXPECT_LT(o.simulated.back(), 1e-3 * o.simulated.front());
}

TEST(LearningLawsStudy, LeadIsPredictedAsItRuns) {
  // Non-causal: the spectral radius from E whole on both paths, the transient as simulated.
  const Outcome o = Study(kExample1, {"repetitions=20", "learning.rule=lead", "axes.0.lead=1",
                                      "axes.1.lead=2", "axes.0.gain=1", "axes.1.gain=1"});
  ExpectPredictionIsTheRun(o, "lead");
}

TEST(LearningLawsStudy, NormOptimalAxesGetTheirOwnLiftedPlant) {
  // Example 1 is time-invariant: P_i Toeplitz, its first column (C_i A_i^k B_i) suffices.
  Scenario lti = LoadScenario(kExample1, {"learning.rule=norm_optimal", "axes.0.rule=pd"});
  const PreparedStudy study = PrepareStudy(lti, RefuseUnstable::kNever);
  EXPECT_FALSE(study.scenario.axes[0].impulse_response) << "pd needs no P_0";
  ASSERT_TRUE(study.scenario.axes[1].impulse_response);
  const Eigen::VectorXd& h = *study.scenario.axes[1].impulse_response;
  for (int k = 0; k < 50; ++k) EXPECT_NEAR(h(k), 0.077 * std::pow(0.923, k), 1e-15) << k;
  // The linearized robot varies along the trajectory: the whole block.
  const PreparedStudy robot =
      PrepareStudy(LoadScenario(kExample2, {"plant.model=linearized", "axes.0.rule=norm_optimal"}),
                   RefuseUnstable::kNever);
  ASSERT_TRUE(robot.scenario.axes[0].lifted_plant);
  EXPECT_FALSE(robot.scenario.axes[0].impulse_response);
  const SampledLinearModel model = robot.plant->Linearize(OutputKind::kPosition);
  EXPECT_EQ(*robot.scenario.axes[0].lifted_plant,
            DecoupledLiftedPlant(LiftedPlant(model), 2, 0));
}

TEST(LearningLawsStudy, RefuseUnstableSeesANonCausalLaw) {
  // lead's E is not block triangular: the refusal computes ρ of E whole.
  Scenario scenario = LoadScenario(kExample1, {"learning.rule=lead", "axes.0.lead=1",
                                               "axes.0.gain=40", "learning.refuse_unstable=true"});
  EXPECT_THROW(PrepareStudy(scenario), ScenarioError);
  // learning.require likewise: lead by m > 0 leaves e(1) uncorrected, ρ(E) = 1 exactly.
  EXPECT_THROW(PrepareStudy(LoadScenario(kExample1, {"learning.rule=lead", "axes.0.lead=1",
                                                     "learning.require=asymptotic"})),
               ScenarioError);
  EXPECT_NO_THROW(PrepareStudy(LoadScenario(kExample1, {"learning.rule=lead",
                                                        "learning.require=asymptotic"})));
}

}  // namespace
}  // namespace dlc
