// limits.saturate_input in the in-process study against a hand computation: the plant applies
// the input clipped to the limit, the report shows the applied input, and learning goes on
// from it (u^{j+1} = sat(u^j) + φ e^j), as an agent's does from its history; an agent that
// gets no history (lock-step) learns the same from its own input clipped.

#include <algorithm>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "dlc/learning/axis_learner.h"
#include "dlc/scenario/process_config.h"
#include "dlc/study/study.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

double Clip(double u, double limit) { return std::max(-limit, std::min(limit, u)); }

TEST(SaturationTest, LearningUsesTheAppliedInputAsComputedByHand) {
  const test::FreshDir dir("saturation");
  const std::string path = (dir.path() / "sat.yaml").string();
  std::ofstream(path) << "name: sat\nrepetitions: 4\nsample_time: 0.25\nduration: 0.5\n"
                         "plant: {type: coupled_lti, subsystems: [{A: 0.5, B: 1, C: 1}]}\n"
                         "axes: [{trajectory: s2, scale: 4, gain: 0.8}]\n"
                         "learning: {rule: integral, initial_input: desired}\n"
                         "limits: {saturate_input: 1.5}\n";
  const Scenario scenario = LoadScenario(path);
  const RunRecord record = RunInProcessStudy(scenario);
  ASSERT_EQ(record.repetitions.size(), 4u);

  // By hand: x(k+1) = 0.5 x(k) + sat(u(k)), y = x, x(0) = 0; u ← sat(u) + 0.8 e(k+1).
  const Trajectory desired = Trajectory::Shape("s2", 0.0, 4.0);
  const double y_star[3] = {desired.Position(0.0), desired.Position(0.25), desired.Position(0.5)};
  double u[2] = {y_star[1], y_star[2]};  // initial_input: desired, u(k) = y*(k+1)
  ASSERT_GT(u[1], 1.5) << "the case must saturate";
  bool clipped = false;
  for (int rep = 0; rep < 4; ++rep) {
    const AxisRepetitionReport& report = record.repetitions[rep][0];
    const double applied[2] = {Clip(u[0], 1.5), Clip(u[1], 1.5)};
    clipped = clipped || applied[1] != u[1] || applied[0] != u[0];
    const double x1 = applied[0], x2 = 0.5 * x1 + applied[1];
    SCOPED_TRACE("repetition " + std::to_string(rep + 1));
    EXPECT_DOUBLE_EQ(report.input(0), applied[0]);
    EXPECT_DOUBLE_EQ(report.input(1), applied[1]);
    EXPECT_LE(report.input.cwiseAbs().maxCoeff(), 1.5);
    EXPECT_DOUBLE_EQ(report.output(1), x1);
    EXPECT_DOUBLE_EQ(report.output(2), x2);
    u[0] = applied[0] + 0.8 * (y_star[1] - x1);
    u[1] = applied[1] + 0.8 * (y_star[2] - x2);
  }
  EXPECT_TRUE(clipped);

  // A lock-step agent hears only its outputs: with its file's limit it learns the same input.
  PreparedStudy prepared = PrepareStudy(scenario);
  AxisLearner agent = MakeAxisLearner(AxisConfigOf(prepared.scenario, 0));
  for (int rep = 0; rep < 4; ++rep) {
    const AxisRepetitionReport& truth = record.repetitions[rep][0];
    for (int k = 0; k <= 2; ++k) agent.RecordOutput(k, truth.output(k));
    const AxisRepetitionReport learned = agent.FinishRepetition();
    EXPECT_EQ(learned.input, truth.input) << "repetition " << rep + 1;
  }
}

}  // namespace
}  // namespace dlc
