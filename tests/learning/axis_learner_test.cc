#include "dlc/learning/axis_learner.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace dlc {
namespace {

using ::testing::HasSubstr;

// A first-order plant for one axis, x(k+1) = a x(k) + u(k), y = c x, x(0) = 0.
struct ScalarPlant {
  double a = 0.9, c = 0.1;

  // Runs one repetition with the learner's inputs and records y(0..p).
  void Run(AxisLearner& learner) const {
    double x = 0.0;
    learner.RecordOutput(0, c * x);
    for (int k = 0; k < learner.steps(); ++k) {
      x = a * x + learner.Input(k);
      learner.RecordOutput(k + 1, c * x);
    }
  }
};

Eigen::VectorXd RampSamples(int p) { return Eigen::VectorXd::LinSpaced(p + 1, 0.0, 1.0); }

TEST(AxisLearner, ReportsErrorsAndAppliesTheLaw) {
  // p = 4, desired 0..4, outputs chosen by hand.
  const Eigen::VectorXd desired = Eigen::VectorXd::LinSpaced(5, 0.0, 4.0);
  const Eigen::VectorXd initial = (Eigen::VectorXd(4) << 0.5, -1.0, 2.0, 0.25).finished();
  AxisLearner learner(0, desired, LearningLaw::Integral(2.0, 4), initial);
  EXPECT_EQ(learner.next_repetition(), 1);
  const double outputs[5] = {7.0, 1.5, 2.0, 2.0, 4.0};  // y(0) does not enter the error
  for (int k = 4; k >= 0; --k) {
    EXPECT_FALSE(learner.has_all_outputs());
    learner.RecordOutput(k, outputs[k]);
  }
  ASSERT_TRUE(learner.has_all_outputs());

  const AxisRepetitionReport report = learner.FinishRepetition();
  // e(1..4) = [−0.5, 0, 1, 0].
  EXPECT_EQ(report.rep, 1);
  EXPECT_EQ(report.axis, 0);
  EXPECT_DOUBLE_EQ(report.max_abs_error, 1.0);
  EXPECT_DOUBLE_EQ(report.rms_error, std::sqrt((0.25 + 1.0) / 4.0));
  EXPECT_EQ(report.desired, desired);
  EXPECT_EQ(report.output, Eigen::Map<const Eigen::VectorXd>(outputs, 5));
  EXPECT_EQ(report.input, initial);  // as applied, before the update

  const Eigen::VectorXd expected_input = initial + 2.0 * Eigen::Vector4d(-0.5, 0.0, 1.0, 0.0);
  for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(learner.Input(k), expected_input(k));
  EXPECT_EQ(learner.memory().last_error, Eigen::Vector4d(-0.5, 0.0, 1.0, 0.0));
  EXPECT_EQ(learner.memory().completed_repetitions, 1);
  EXPECT_EQ(learner.next_repetition(), 2);
  EXPECT_FALSE(learner.has_all_outputs());  // a new repetition starts empty
}

TEST(AxisLearner, AlternatingUpdateByHand) {
  const Eigen::VectorXd desired = (Eigen::VectorXd(4) << 0.0, 1.0, 3.0, 2.0).finished();
  AxisLearner learner(2, desired, LearningLaw::Alternating(0.5, 3), Eigen::VectorXd::Zero(3));
  for (int k = 0; k <= 3; ++k) learner.RecordOutput(k, 0.0);
  learner.RecordOutput(2, 1.0);  // overwrites: e = [1, 2, 2]
  const AxisRepetitionReport report = learner.FinishRepetition();
  EXPECT_DOUBLE_EQ(report.max_abs_error, 2.0);
  EXPECT_DOUBLE_EQ(report.rms_error, std::sqrt(9.0 / 3.0));
  // δu = 0.5·[e1, e2 − e1, e3 − e2 + e1] = [0.5, 0.5, 0.5].
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(learner.Input(k), 0.5);
  EXPECT_EQ(report.axis, 2);
}

TEST(AxisLearner, ConvergesOnAPlant) {
  // The learning eigenvalue 1 − cφ = 0.66 makes the error decay; check it really does.
  const ScalarPlant plant;
  const int p = 20;
  AxisLearner learner(0, RampSamples(p), LearningLaw::Alternating(0.34 / plant.c, p),
                      Eigen::VectorXd::Zero(p));
  double first = 0.0, last = 0.0;
  for (int j = 1; j <= 60; ++j) {
    plant.Run(learner);
    const AxisRepetitionReport report = learner.FinishRepetition();
    if (j == 1) first = report.max_abs_error;
    last = report.max_abs_error;
  }
  EXPECT_GT(first, 0.5);
  EXPECT_LT(last, 1e-6 * first);
}

TEST(AxisLearner, RestoreResumesExactly) {
  const ScalarPlant plant;
  const int p = 15;
  const auto make = [&] {
    return AxisLearner(1, RampSamples(p), LearningLaw::Alternating(2.0, p), RampSamples(p).tail(p));
  };
  AxisLearner uninterrupted = make();
  std::vector<Eigen::VectorXd> inputs;
  std::vector<AxisRepetitionReport> reports;
  for (int j = 1; j <= 8; ++j) {
    inputs.push_back(uninterrupted.memory().input);
    plant.Run(uninterrupted);
    reports.push_back(uninterrupted.FinishRepetition());
  }

  const test::FreshDir dir("restart");
  const std::string path = (dir / "axis1.mem").string();
  {
    AxisLearner first_life = make();
    for (int j = 1; j <= 3; ++j) {
      plant.Run(first_life);
      first_life.FinishRepetition();
      first_life.memory().Save(path);
    }
    // Dies in the middle of repetition 4: outputs recorded but never finished.
    first_life.RecordOutput(0, 0.0);
    first_life.RecordOutput(1, 123.0);
  }
  AxisLearner second_life = make();
  const std::optional<AxisMemory> saved = AxisMemory::Load(path);
  ASSERT_TRUE(saved.has_value());
  second_life.Restore(*saved);
  EXPECT_EQ(second_life.next_repetition(), 4);
  EXPECT_FALSE(second_life.has_all_outputs());
  for (int j = 4; j <= 8; ++j) {
    EXPECT_EQ(second_life.memory().input, inputs[j - 1]) << "repetition " << j;  // bit-exact
    plant.Run(second_life);
    const AxisRepetitionReport report = second_life.FinishRepetition();
    EXPECT_EQ(report.rep, j);
    EXPECT_EQ(report.max_abs_error, reports[j - 1].max_abs_error);
    EXPECT_EQ(report.rms_error, reports[j - 1].rms_error);
  }
  EXPECT_TRUE(second_life.memory() == uninterrupted.memory());
}

TEST(AxisLearner, PreconditionsThrow) {
  const int p = 5;
  const LearningLaw law = LearningLaw::Integral(1.0, p);
  EXPECT_THROW(AxisLearner(0, Eigen::VectorXd::Zero(p), law, Eigen::VectorXd::Zero(p)),
               std::invalid_argument);
  EXPECT_THROW(AxisLearner(0, Eigen::VectorXd::Zero(p + 1), law, Eigen::VectorXd::Zero(p + 1)),
               std::invalid_argument);
  EXPECT_THROW(AxisLearner(-1, Eigen::VectorXd::Zero(p + 1), law, Eigen::VectorXd::Zero(p)),
               std::invalid_argument);

  AxisLearner learner(0, Eigen::VectorXd::Zero(p + 1), law, Eigen::VectorXd::Zero(p));
  EXPECT_THROW(learner.RecordOutput(-1, 0.0), std::logic_error);
  EXPECT_THROW(learner.RecordOutput(p + 1, 0.0), std::logic_error);
  for (int k = 0; k < p; ++k) learner.RecordOutput(k, 0.0);
  try {
    learner.FinishRepetition();
    FAIL() << "expected std::logic_error";
  } catch (const std::logic_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("y(5)"));
  }
  EXPECT_EQ(learner.next_repetition(), 1);  // nothing learned from the failed attempt

  AxisMemory other_axis = learner.memory();
  other_axis.axis = 1;
  EXPECT_THROW(learner.Restore(other_axis), std::invalid_argument);
  AxisMemory other_steps = learner.memory();
  other_steps.input = Eigen::VectorXd::Zero(p + 2);
  EXPECT_THROW(learner.Restore(other_steps), std::invalid_argument);
}

Scenario OneAxisScenario(OutputKind output, InitialInput initial) {
  Scenario scenario;
  scenario.sample_time = 0.02;
  scenario.duration = 1.0;
  scenario.learning.rule = LearningRule::kAlternating;
  scenario.learning.output = output;
  scenario.learning.initial_input = initial;
  scenario.axes.resize(2);
  scenario.axes[0].trajectory = Trajectory::Shape("s2");
  scenario.axes[0].input_influence = 0.077;
  scenario.axes[1].trajectory = Trajectory::Shape("s1");
  scenario.axes[1].input_influence = 0.099;
  return scenario;
}

TEST(MakeAxisLearner, DesiredAndInitialInputFromScenario) {
  const Scenario scenario = OneAxisScenario(OutputKind::kPosition, InitialInput::kDesired);
  const Trajectory s1 = Trajectory::Shape("s1");
  const AxisLearner learner = MakeAxisLearner(scenario, 1);
  ASSERT_EQ(learner.steps(), 50);
  EXPECT_EQ(learner.axis(), 1);
  ASSERT_EQ(learner.desired().size(), 51);
  for (int k = 0; k <= 50; ++k) EXPECT_DOUBLE_EQ(learner.desired()(k), s1.Position(k * 0.02));
  for (int k = 0; k < 50; ++k) EXPECT_DOUBLE_EQ(learner.Input(k), s1.Position((k + 1) * 0.02));
  EXPECT_EQ(DesiredSamples(scenario, 1), learner.desired());
}

TEST(MakeAxisLearner, VelocityOutputAndZeroInput) {
  const Scenario scenario = OneAxisScenario(OutputKind::kVelocity, InitialInput::kZero);
  const Trajectory s2 = Trajectory::Shape("s2");
  const AxisLearner learner = MakeAxisLearner(scenario, 0);
  for (int k = 0; k <= 50; ++k) EXPECT_DOUBLE_EQ(learner.desired()(k), s2.Velocity(k * 0.02));
  for (int k = 0; k < 50; ++k) EXPECT_EQ(learner.Input(k), 0.0);
}

TEST(MakeAxisLearner, UnresolvedInfluenceIsAScenarioError) {
  Scenario scenario = OneAxisScenario(OutputKind::kPosition, InitialInput::kZero);
  scenario.axes[1].input_influence.reset();
  EXPECT_THROW(MakeAxisLearner(scenario, 1), ScenarioError);
  EXPECT_THROW(MakeAxisLearner(scenario, 5), ScenarioError);
}

}  // namespace
}  // namespace dlc
