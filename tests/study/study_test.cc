// The in-process study against independent truth: the lifted-system prediction e^j = E e^{j-1},
// the plant's own pulse response, and the paper's convergence claims.

#include "dlc/study/study.h"

#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/plants/plant.h"

namespace dlc {
namespace {

const std::string kExample1 = std::string(DLC_SOURCE_DIR) + "/scenarios/example1.yaml";
const std::string kExample2 = std::string(DLC_SOURCE_DIR) + "/scenarios/example2.yaml";

// e^j lifted time step by time step: index k·m + i holds e_i(k+1) (lifted_analysis.h).
Eigen::VectorXd LiftedError(const std::vector<AxisRepetitionReport>& reports) {
  const int m = static_cast<int>(reports.size());
  const int p = static_cast<int>(reports.front().input.size());
  Eigen::VectorXd lifted(p * m);
  for (int i = 0; i < m; ++i) {
    const Eigen::VectorXd e = reports[i].desired - reports[i].output;
    for (int k = 0; k < p; ++k) lifted(k * m + i) = e(k + 1);
  }
  return lifted;
}

// Every repetition's errors are E times the previous one's: the study runs the plant and the
// learners the lifted analysis describes. Returns the worst relative mismatch.
double WorstLiftedMismatch(const Scenario& loaded, int repetitions) {
  Scenario scenario = loaded;
  scenario.repetitions = repetitions;
  scenario.plot_repetitions = {1};
  const std::unique_ptr<Plant> plant = MakePlant(scenario);
  ResolveInputInfluences(scenario, *plant);
  const LiftedAnalysis analysis = AnalyzeScenario(scenario, *plant);
  const RunRecord record = RunInProcessStudy(scenario);
  EXPECT_EQ(static_cast<int>(record.repetitions.size()), repetitions);
  double worst = 0.0;
  for (int j = 1; j < repetitions; ++j) {
    const Eigen::VectorXd previous = LiftedError(record.repetitions[j - 1]);
    const Eigen::VectorXd predicted = analysis.E * previous;
    const Eigen::VectorXd simulated = LiftedError(record.repetitions[j]);
    worst = std::max(worst, (simulated - predicted).norm() / predicted.norm());
  }
  return worst;
}

TEST(StudyTest, Example1ErrorsFollowTheLiftedSystem) {
  const Scenario scenario = LoadScenario(kExample1, {"plant.coupling=5"});
  const double worst = WorstLiftedMismatch(scenario, 12);
  std::cout << "worst relative mismatch " << worst << "\n";
  EXPECT_LT(worst, 1e-10);
}

TEST(StudyTest, LinearizedRobotErrorsFollowTheLiftedSystem) {
  // The linearized plant is affine in u (the repetitive disturbance w), so differences of
  // errors, and hence e^j = E e^{j-1}, follow the lifted model exactly.
  const Scenario scenario =
      LoadScenario(kExample2, {"plant.model=linearized", "sample_time=0.1"});
  const double worst = WorstLiftedMismatch(scenario, 12);
  std::cout << "worst relative mismatch " << worst << "\n";
  EXPECT_LT(worst, 1e-10);
}

TEST(StudyTest, ThreeAxisChainFollowsTheLiftedSystemAndConverges) {
  // Three axes, one of them a second-order state-space subsystem: nothing is specific to two.
  const Scenario scenario =
      LoadScenario(std::string(DLC_SOURCE_DIR) + "/scenarios/three_axis_chain.yaml");
  ASSERT_EQ(scenario.num_axes(), 3);
  EXPECT_LT(WorstLiftedMismatch(scenario, 10), 1e-10);

  const RunRecord record = RunInProcessStudy(scenario);
  ASSERT_EQ(static_cast<int>(record.repetitions.size()), scenario.repetitions);
  for (const AxisRepetitionReport& report : record.repetitions.back()) {
    EXPECT_LT(report.max_abs_error, 1e-3) << "axis " << report.axis;
    // and it learned: far below the first repetition's error
    EXPECT_LT(report.max_abs_error, 1e-3 * record.repetitions.front()[report.axis].max_abs_error);
  }
}

TEST(StudyTest, NonlinearRobotIsNotExactlyTheLiftedSystem) {
  // Sanity check of the check above: the nonlinear plant departs from its linearization, so
  // the same comparison must show a visible mismatch.
  const Scenario scenario = LoadScenario(kExample2, {"plant.model=nonlinear"});
  const double worst = WorstLiftedMismatch(scenario, 4);
  std::cout << "worst relative mismatch " << worst << "\n";
  EXPECT_GT(worst, 1e-8);
}

TEST(StudyTest, InputInfluencesOfExample1AreCTimesB) {
  Scenario scenario = LoadScenario(kExample1, {"plant.coupling=5"});
  const std::unique_ptr<Plant> plant = MakePlant(scenario);
  ResolveInputInfluences(scenario, *plant);
  ASSERT_TRUE(scenario.axes[0].input_influence && scenario.axes[1].input_influence);
  EXPECT_DOUBLE_EQ(*scenario.axes[0].input_influence, 0.099);  // C_0 = 0.099, B = I
  EXPECT_DOUBLE_EQ(*scenario.axes[1].input_influence, 0.077);
  // Eigenvalue 0.66 per axis; the coupling cannot move the lifted spectrum (Result 1).
  EXPECT_NEAR(AnalyzeScenario(scenario, *plant).spectral_radius, 0.66, 1e-12);
}

TEST(StudyTest, ResolveKeepsInfluencesTheScenarioGives) {
  Scenario scenario = LoadScenario(kExample1);
  scenario.axes[1].input_influence = 0.5;
  const std::unique_ptr<Plant> plant = MakePlant(scenario);
  ResolveInputInfluences(scenario, *plant);
  EXPECT_DOUBLE_EQ(*scenario.axes[0].input_influence, 0.099);
  EXPECT_DOUBLE_EQ(*scenario.axes[1].input_influence, 0.5);
}

// Axis `axis`'s own output one sample after a pulse ±`pulse` on its own input, divided by the
// pulse: a second, simulation-based measure of C_iB_i(0).
double PulseResponse(Plant& plant, int axis, double pulse) {
  auto respond = [&](double u_axis) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(plant.num_axes());
    u(axis) = u_axis;
    plant.Reset();
    plant.Step(u);
    return plant.Measure()[axis].position;
  };
  return (respond(pulse) - respond(-pulse)) / (2 * pulse);
}

TEST(StudyTest, RobotInputInfluenceMatchesThePlantsPulseResponse) {
  // The linearized plant is affine in u: its pulse response is C B(0) exactly.
  Scenario linear = LoadScenario(kExample2, {"plant.model=linearized"});
  const std::unique_ptr<Plant> linear_plant = MakePlant(linear);
  ResolveInputInfluences(linear, *linear_plant);
  // The nonlinear plant without learning input leaves the desired trajectory it was linearized
  // about (the repetitive disturbance w), so its pulse response agrees only to a few percent.
  Scenario nonlinear = LoadScenario(kExample2, {"plant.model=nonlinear"});
  const std::unique_ptr<Plant> nonlinear_plant = MakePlant(nonlinear);
  ResolveInputInfluences(nonlinear, *nonlinear_plant);
  for (int axis = 0; axis < 2; ++axis) {
    const double influence = *linear.axes[axis].input_influence;
    EXPECT_GT(influence, 0.0);
    EXPECT_NEAR(PulseResponse(*linear_plant, axis, 1.0), influence, 1e-9 * influence)
        << "axis " << axis;
    // Both plants linearize to the same model.
    EXPECT_NEAR(*nonlinear.axes[axis].input_influence, influence, 1e-9 * influence);
    EXPECT_NEAR(PulseResponse(*nonlinear_plant, axis, 1e-2), influence, 0.05 * influence)
        << "axis " << axis;
  }
}

// Nothing on the study's path is p × p: at p = 10^5 one dense L_i or lifted matrix would be
// 80 GB (std::bad_alloc), while every rule's learning is O(p).
TEST(StudyTest, Example1RunsAtOneHundredThousandStepsForEveryRecursiveRule) {
  for (const char* rule : {"alternating", "integral", "alternating_eigenvalue"}) {
    const RunRecord record = RunInProcessStudy(LoadScenario(
        kExample1, {"plant.coupling=5", "sample_time=0.00001", "repetitions=2",
                    std::string("learning.rule=") + rule}));
    ASSERT_EQ(record.repetitions.size(), 2u) << rule;
    EXPECT_EQ(record.repetitions.back().front().input.size(), 100000) << rule;
  }
}

TEST(StudyTest, Example1ConvergesForStrongCouplingAndAxis1IgnoresIt) {
  const RunRecord strong = RunInProcessStudy(LoadScenario(kExample1, {"plant.coupling=5"}));
  const RunRecord none = RunInProcessStudy(LoadScenario(kExample1, {"plant.coupling=0"}));
  ASSERT_EQ(strong.repetitions.size(), 51u);
  ASSERT_EQ(none.repetitions.size(), 51u);
  for (const AxisRepetitionReport& report : strong.repetitions.back()) {
    EXPECT_EQ(report.rep, 51);
    EXPECT_LT(report.max_abs_error, 1e-3) << "axis " << report.axis;
  }
  // The transients grow with a: axis 0's first-repetitions error is larger with a = 5.
  EXPECT_GT(strong.repetitions[1][0].max_abs_error, 10 * none.repetitions[1][0].max_abs_error);
  // x1 never sees x0 (A(1,0) = 0), so axis 1 is bit-identical for every a.
  for (size_t j = 0; j < strong.repetitions.size(); ++j) {
    EXPECT_EQ(strong.repetitions[j][1].max_abs_error, none.repetitions[j][1].max_abs_error);
    EXPECT_EQ(strong.repetitions[j][1].output, none.repetitions[j][1].output) << "rep " << j + 1;
    EXPECT_EQ(strong.repetitions[j][1].input, none.repetitions[j][1].input) << "rep " << j + 1;
  }
}

TEST(StudyTest, RobotConvergesAtTenthOfASecondNonlinearAndLinearizedAlike) {
  const RunRecord nonlinear =
      RunInProcessStudy(LoadScenario(kExample2, {"plant.model=nonlinear", "sample_time=0.1"}));
  const RunRecord linearized =
      RunInProcessStudy(LoadScenario(kExample2, {"plant.model=linearized", "sample_time=0.1"}));
  for (const RunRecord* record : {&nonlinear, &linearized}) {
    ASSERT_EQ(record->repetitions.size(), 51u);
    const std::vector<AxisRepetitionReport>& first = record->repetitions.front();
    const std::vector<AxisRepetitionReport>& last = record->repetitions.back();
    // Measured: about 1.7e-4 m and 1.3e-3 rad at repetition 51 (spec: order 1e-4 and 1e-3),
    // from 0.2 m and 0.3 rad at repetition 1.
    EXPECT_LT(last[0].max_abs_error, 5e-4);
    EXPECT_LT(last[1].max_abs_error, 5e-3);
    for (int axis = 0; axis < 2; ++axis) {
      EXPECT_LT(last[axis].max_abs_error, 1e-2 * first[axis].max_abs_error) << "axis " << axis;
    }
  }
  // The paper: learning on the nonlinear and the linearized model is "very similar".
  for (int axis = 0; axis < 2; ++axis) {
    const double ratio = nonlinear.repetitions.back()[axis].max_abs_error /
                         linearized.repetitions.back()[axis].max_abs_error;
    EXPECT_GT(ratio, 0.5) << "axis " << axis;
    EXPECT_LT(ratio, 2.0) << "axis " << axis;
  }
}

TEST(StudyTest, ToleranceStopsTheStudyEarly) {
  Scenario scenario = LoadScenario(kExample1, {"plant.coupling=0"});
  scenario.tolerance = 1e-2;
  const RunRecord record = RunInProcessStudy(scenario);
  ASSERT_LT(record.repetitions.size(), 51u);
  for (const AxisRepetitionReport& report : record.repetitions.back()) {
    EXPECT_LT(report.max_abs_error, 1e-2);
  }
  // The repetition before the last was not yet within tolerance on some axis.
  const std::vector<AxisRepetitionReport>& before = record.repetitions.rbegin()[1];
  EXPECT_TRUE(before[0].max_abs_error >= 1e-2 || before[1].max_abs_error >= 1e-2);
}

TEST(StudyTest, CallbackSeesEveryRepetitionInOrder) {
  Scenario scenario = LoadScenario(kExample1);
  std::vector<int> seen;
  const RunRecord record =
      RunInProcessStudy(scenario, [&](const std::vector<AxisRepetitionReport>& reports) {
        ASSERT_EQ(reports.size(), 2u);
        EXPECT_EQ(reports[0].axis, 0);
        EXPECT_EQ(reports[1].axis, 1);
        EXPECT_EQ(reports[0].rep, reports[1].rep);
        seen.push_back(reports[0].rep);
      });
  ASSERT_EQ(seen.size(), record.repetitions.size());
  for (size_t j = 0; j < seen.size(); ++j) EXPECT_EQ(seen[j], static_cast<int>(j) + 1);
}

TEST(StudyTest, RefusesDivergingLearningWhenAsked) {
  // λ = 2.5 gives |1 - C_iB_i φ_i| = 2.5 at every step: the lifted E has spectral radius 2.5.
  Scenario scenario = LoadScenario(kExample1, {"plant.coupling=5"});
  scenario.learning.eigenvalue = 2.5;
  scenario.learning.refuse_unstable = true;
  try {
    RunInProcessStudy(scenario);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("learning.eigenvalue"), std::string::npos) << message;
    EXPECT_NE(message.find("spectral radius 2.5 >= 1"), std::string::npos) << message;
    EXPECT_NE(message.find("refuse_unstable=false"), std::string::npos) << message;
  }
  // Not refused, the same learning runs and its errors grow.
  scenario.learning.refuse_unstable = false;
  scenario.repetitions = 10;
  scenario.plot_repetitions = {1};
  const RunRecord record = RunInProcessStudy(scenario);
  EXPECT_GT(record.repetitions.back()[1].max_abs_error,
            10 * record.repetitions.front()[1].max_abs_error);
}

TEST(StudyTest, RefuseUnstableLetsConvergentLearningRun) {
  Scenario scenario = LoadScenario(kExample1, {"learning.refuse_unstable=true"});
  EXPECT_EQ(RunInProcessStudy(scenario).repetitions.size(), 51u);
}

TEST(StudyTest, PrepareStudyResolvesInfluencesAndRefusesOnlyWhenAsked) {
  Scenario scenario = LoadScenario(kExample1, {"plant.coupling=5"});
  scenario.learning.eigenvalue = 2.5;
  scenario.learning.refuse_unstable = true;
  // The same resolution as by hand: the plant's C·B(0) diagonal.
  Scenario by_hand = scenario;
  ResolveInputInfluences(by_hand, *MakePlant(by_hand));

  const PreparedStudy analyzed = PrepareStudy(scenario, RefuseUnstable::kNever);
  ASSERT_NE(analyzed.plant, nullptr);
  EXPECT_EQ(analyzed.plant->num_axes(), 2);
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(analyzed.scenario.axes[i].input_influence.has_value());
    EXPECT_EQ(*analyzed.scenario.axes[i].input_influence, *by_hand.axes[i].input_influence);
  }
  try {
    PrepareStudy(scenario);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("spectral radius 2.5 >= 1"), std::string::npos)
        << e.what();
  }
}

// The guard comes with the prepared study, equal to one computed apart from it, and its refusal
// is the same as that of a study prepared without it.
TEST(StudyTest, PrepareStudyReturnsTheForecastWhenAsked) {
  const Scenario scenario = LoadScenario(kExample1, {});
  EXPECT_FALSE(PrepareStudy(scenario).forecast.has_value());
  const PreparedStudy study =
      PrepareStudy(scenario, RefuseUnstable::kAsScenarioSays, StudyForecast::kCompute);
  ASSERT_TRUE(study.forecast.has_value());
  const LearningForecast apart = ForecastStudy(study.scenario, *study.plant);
  EXPECT_EQ(study.forecast->spectral_radius, apart.spectral_radius);
  EXPECT_EQ(study.forecast->max_singular_value, apart.max_singular_value);
  EXPECT_EQ(study.forecast->has_max_singular_value, apart.has_max_singular_value);
  EXPECT_EQ(study.forecast->growth.key, apart.growth.key);
  EXPECT_EQ(ForecastLine(*study.forecast), ForecastLine(apart));

  Scenario diverging = LoadScenario(kExample1, {"plant.coupling=5"});
  diverging.learning.eigenvalue = 2.5;
  diverging.learning.refuse_unstable = true;
  std::string without, with;
  try {
    PrepareStudy(diverging);
  } catch (const ScenarioError& e) {
    without = e.what();
  }
  try {
    PrepareStudy(diverging, RefuseUnstable::kAsScenarioSays, StudyForecast::kCompute);
  } catch (const ScenarioError& e) {
    with = e.what();
  }
  EXPECT_NE(without.find("spectral radius 2.5 >= 1"), std::string::npos) << without;
  EXPECT_EQ(with, without);
  const PreparedStudy reported =
      PrepareStudy(diverging, RefuseUnstable::kNever, StudyForecast::kCompute);
  ASSERT_TRUE(reported.forecast.has_value());
  EXPECT_TRUE(reported.forecast->diverges());
}

TEST(StudyTest, PrepareStudyRefusesAMissingAxis) {
  Scenario scenario = LoadScenario(kExample1, {});
  scenario.axes.pop_back();
  try {
    PrepareStudy(scenario, RefuseUnstable::kNever);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("axes: "), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dlc
