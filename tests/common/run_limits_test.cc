// Run limits: LimitExceeded names the first axis beyond a limit; the in-process study, `dlc
// simulate` and the coordinator stop a diverging run there instead of running on to 1e18.
#include "dlc/common/run_limits.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "dlc/study/study.h"
#include "dlc/scenario/scenario.h"
#include "dlc/scenario/scenario_readers.h"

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
  // Without the shipped scenario's limits: `free` runs on.
  const std::vector<std::string> diverging = {"plant.coupling=5", "learning.eigenvalue=1.5",
                                              "repetitions=51", "limits.max_error=0",
                                              "limits.max_input=0"};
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

TEST(RunLimitsTest, NonFiniteNamesTheRepetitionTheAxisAndWhat) {
  std::vector<AxisRepetitionReport> reports = {Report(0, 2.0, 3.0), Report(1, 5.0, 7.0)};
  for (AxisRepetitionReport& r : reports) {
    r.desired = r.output = Eigen::VectorXd::Zero(4);
  }
  EXPECT_EQ(NonFiniteIn(reports), "");
  reports[1].output(3) = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(NonFiniteIn(reports),
            "repetition 4, axis 1: y(3) -inf is not finite: learning runs away (dlc analyze says "
            "whether it converges); lower learning.eigenvalue or the gain, and set "
            "limits.max_error to stop such a run before it overflows");
  reports[0].rms_error = std::numeric_limits<double>::infinity();
  EXPECT_EQ(NonFiniteIn(reports).rfind("repetition 4, axis 0: rms(e) inf is not finite", 0), 0u);
  EXPECT_EQ(NonFiniteNextInput(4, 1, Eigen::VectorXd::Ones(3)), "");
  EXPECT_EQ(NonFiniteNextInput(4, 1, Eigen::VectorXd::Constant(3, NAN))
                .rfind("repetition 4, axis 1: the input learned for repetition 5 is not finite", 0),
            0u);
}

// The issue: axes.0.gain=1e6 ran to inf, then nan, and exited 0; dlc plot then refused the
// folder. Now the study stops before the first repetition with a number that is not finite,
// and every repetition it keeps is finite and the free run's.
TEST(RunLimitsTest, TheStudyStopsBeforeARepetitionThatIsNotFinite) {
  const Scenario runaway = LoadScenario(DLC_SOURCE_DIR "/scenarios/example1.yaml",
                                        {"axes.0.gain=1e6", "limits.max_error=0",
                                         "limits.max_input=0", "repetitions=200"});
  const RunRecord record = RunInProcessStudy(runaway);
  ASSERT_FALSE(record.stopped_by.empty());
  const int done = static_cast<int>(record.repetitions.size());
  ASSERT_GT(done, 1);
  ASSERT_LT(done, 200);
  EXPECT_EQ(record.stopped_by.rfind("repetition " + std::to_string(done + 1) + ", axis 0: ", 0),
            0u)
      << record.stopped_by;
  EXPECT_NE(record.stopped_by.find("is not finite"), std::string::npos) << record.stopped_by;
  for (const std::vector<AxisRepetitionReport>& reports : record.repetitions) {
    EXPECT_EQ(NonFiniteIn(reports), "") << "repetition " << reports.front().rep;
  }
  // The repetitions kept are the free run's: one repetition fewer gives the same ones.
  Scenario shorter = runaway;
  shorter.repetitions = done;
  const RunRecord free = RunInProcessStudy(shorter);
  ASSERT_EQ(free.repetitions.size(), record.repetitions.size());
  EXPECT_EQ(free.repetitions.back()[0].max_abs_error, record.repetitions.back()[0].max_abs_error);
}

TEST(RunLimitsTest, AnEarlyStopAtTheToleranceSaysWhereAndWhy) {
  std::vector<AxisRepetitionReport> last = {Report(0, 2e-4, 1.0), Report(1, 9e-4, 1.0)};
  EXPECT_EQ(StoppedAtTolerance(last, 51, 1e-3),
            "stopped at repetition 4 of 51: every axis's max|e| is below tolerance 0.001 (the "
            "largest 0.0009, axis 1)");
  EXPECT_EQ(StoppedAtTolerance(last, 4, 1e-3), "") << "the final repetition is no early stop";
  EXPECT_EQ(StoppedAtTolerance(last, 51, 0.0), "") << "no tolerance";
  EXPECT_EQ(StoppedAtTolerance(last, 51, 9e-4), "") << "axis 1 is not below it";
}

TEST(RunLimitsTest, TheLastPlottedRepetitionOfAnEarlyStopIsTheLastRun) {
  // plots.repetitions [1, 2, 3, 5, 10, last] of 51, stopped after 28: last is 28.
  EXPECT_EQ(PlotRepetitionsOfRun({1, 2, 3, 5, 10, 51}, 51, 28),
            (std::vector<int>{1, 2, 3, 5, 10, 28}));
  EXPECT_EQ(PlotRepetitionsOfRun({1, 2, 3, 5, 10, 51}, 51, 4), (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(PlotRepetitionsOfRun({1, 51}, 51, 51), (std::vector<int>{1, 51}));
}

}  // namespace
}  // namespace dlc
