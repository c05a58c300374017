// Run limits: LimitExceeded names the first axis beyond a limit; the in-process study, `dlc
// simulate` and the coordinator stop a diverging run there instead of running on to 1e18.
#include "core/run_limits.h"

#include <gtest/gtest.h>

#include "cli/study.h"
#include "core/scenario.h"

namespace dlc {
namespace {

AxisRepetitionReport Report(int axis, double max_abs_error, double largest_input) {
  AxisRepetitionReport r;
  r.rep = 4;
  r.axis = axis;
  r.max_abs_error = max_abs_error;
  r.input = Eigen::VectorXd::Constant(3, 0.5);
  r.input(1) = -largest_input;
  return r;
}

TEST(RunLimitsTest, NamesTheFirstAxisBeyondALimitAndZeroIsNoLimit) {
  const std::vector<AxisRepetitionReport> reports = {Report(0, 2.0, 3.0), Report(1, 50.0, 7.0)};
  EXPECT_EQ(LimitExceeded(reports, RunLimits{}), "");
  EXPECT_EQ(LimitExceeded(reports, RunLimits{50.0, 7.0}), "") << "at the limit is within it";
  const std::string error = LimitExceeded(reports, RunLimits{10.0, 0.0});
  EXPECT_NE(error.find("repetition 4, axis 1: max|e| 50 is beyond limits.max_error 10"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("lower learning.eigenvalue"), std::string::npos) << error;
  const std::string input = LimitExceeded(reports, RunLimits{0.0, 2.5});
  EXPECT_NE(input.find("axis 0: |u| 3 is beyond limits.max_input 2.5"), std::string::npos)
      << input;
}

TEST(RunLimitsTest, TheStudyStopsAfterTheFirstRepetitionBeyondAndKeepsTheOnesDone) {
  // λ = 1.5: the lifted spectral radius is 1.5, the error grows without bound.
  const std::vector<std::string> diverging = {"plant.coupling=5", "learning.eigenvalue=1.5",
                                              "repetitions=51"};
  const Scenario free = LoadScenario(DLC_SOURCE_DIR "/scenarios/example1.yaml", diverging);
  std::vector<std::string> limited = diverging;
  limited.push_back("limits.max_error=1000");
  const Scenario bounded = LoadScenario(DLC_SOURCE_DIR "/scenarios/example1.yaml", limited);
  const RunRecord all = RunInProcessStudy(free);
  const RunRecord stopped = RunInProcessStudy(bounded);
  ASSERT_EQ(all.repetitions.size(), 51u);
  EXPECT_GT(all.repetitions.back()[0].max_abs_error, 1e6) << "it does diverge";
  EXPECT_TRUE(all.stopped_by.empty());
  ASSERT_LT(stopped.repetitions.size(), 51u);
  ASSERT_FALSE(stopped.stopped_by.empty());
  // Stopped at the first repetition beyond the limit, every one before it within.
  const size_t last = stopped.repetitions.size() - 1;
  for (size_t j = 0; j < stopped.repetitions.size(); ++j) {
    double worst = 0.0;
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(stopped.repetitions[j][i].max_abs_error, all.repetitions[j][i].max_abs_error);
      worst = std::max(worst, stopped.repetitions[j][i].max_abs_error);
    }
    EXPECT_EQ(worst > 1000, j == last) << "repetition " << j + 1;
  }
  EXPECT_NE(stopped.stopped_by.find("repetition " + std::to_string(last + 1)),
            std::string::npos)
      << stopped.stopped_by;
}

TEST(RunLimitsTest, ANegativeLimitIsRefusedNamingTheKey) {
  try {
    LoadScenario(DLC_SOURCE_DIR "/scenarios/example1.yaml", {"limits.max_input=-1"});
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("limits.max_input"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dlc
