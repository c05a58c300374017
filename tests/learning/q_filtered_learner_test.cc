// The Q-filtered update u ← Q(u + L e): Q is SciPy's filtfilt (the pinned values of
// tests/analysis/scipy_filter_cases.h), applied by the learner an agent and dlc simulate both
// build (MakeAxisLearner); without a filter the update is untouched.
#include "dlc/learning/axis_learner.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "tests/analysis/scipy_filter_cases.h"

namespace dlc {
namespace {

const std::string kExample1 = std::string(DLC_SOURCE_DIR) + "/scenarios/example1.yaml";

// The generator's signal (tests/analysis/scipy_filter_cases.py).
Eigen::VectorXd Signal(int n) {
  Eigen::VectorXd x(n);
  for (int k = 0; k < n; ++k) x(k) = ((37 * k) % 101) / 101.0 - 0.5 + 0.01 * k;
  return x;
}

AxisRepetitionReport Finish(AxisLearner& learner, const Eigen::VectorXd& outputs) {
  for (int k = 0; k <= learner.steps(); ++k) learner.RecordOutput(k, outputs(k));
  return learner.FinishRepetition();
}

TEST(QFilteredLearner, TheNextInputIsScipysFiltfiltOfTheUpdate) {
  const scipy_cases::Butterworth& c = scipy_cases::kButterworth[1];  // butter(2, 0.2), p = 10
  ASSERT_EQ(c.order, 2);
  const int p = static_cast<int>(c.filtfilt.size());
  // Gain 1 and outputs y = desired − e with e(k+1) = x(k) − u(k): u + L e is the signal x.
  const Eigen::VectorXd u1 = Eigen::VectorXd::LinSpaced(p, -0.3, 0.4);
  const Eigen::VectorXd desired = Eigen::VectorXd::LinSpaced(p + 1, 0.0, 1.0);
  Eigen::VectorXd outputs = desired;
  outputs.tail(p) -= Signal(p) - u1;
  AxisLearner learner(0, desired, LearningLaw::Integral(1.0, p), u1,
                      ZeroPhaseFilter(ButterworthLowPass(c.order, c.cutoff)));
  Finish(learner, outputs);
  const Eigen::VectorXd& u2 = learner.memory().input;
  for (int k = 0; k < p; ++k) EXPECT_NEAR(u2(k), c.filtfilt[k], 1e-12) << "u(" << k << ")";
}

TEST(QFilteredLearner, RefusesARepetitionNotLongerThanPadlen) {
  try {
    AxisLearner(0, Eigen::VectorXd::Zero(10), LearningLaw::Integral(1.0, 9),
                Eigen::VectorXd::Zero(9), ZeroPhaseFilter(ButterworthLowPass(2, 0.2)));
    FAIL() << "p = 9 accepted for padlen 9";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("needs p >= 10"), std::string::npos) << e.what();
  }
}

TEST(QFilteredLearner, TheScenarioGivesEachAxisItsOwnFilterOrNone) {
  const Scenario plain = LoadScenario(kExample1, {"axes.0.input_influence=0.099",
                                                  "axes.1.input_influence=0.077"});
  Scenario filtered = plain;
  filtered.axes[1].q_filter = QFilterSpec{3, 0.2, {}};
  for (int i = 0; i < 2; ++i) {
    AxisLearner a = MakeAxisLearner(plain, i), b = MakeAxisLearner(filtered, i);
    const int p = a.steps();
    Eigen::VectorXd outputs = Eigen::VectorXd::LinSpaced(p + 1, 0.0, 0.1);
    const Eigen::VectorXd u1 = Finish(a, outputs).input;
    EXPECT_EQ(Finish(b, outputs).input, u1);
    // u¹ + L e, e the desired trajectory minus those outputs: the bare update.
    const Eigen::VectorXd bare =
        u1 + LearningLaw::Alternating((1.0 - 0.66) / plain.axes[i].input_influence.value(), p)
                 .Correction(a.desired().tail(p) - outputs.tail(p));
    EXPECT_EQ(a.memory().input, bare);  // bit for bit, no filter
    if (i == 0) {
      EXPECT_EQ(b.memory().input, bare);
    } else {
      EXPECT_EQ(b.memory().input, ZeroPhaseFilter(ButterworthLowPass(3, 0.2)).Apply(bare));
    }
  }
}

}  // namespace
}  // namespace dlc
