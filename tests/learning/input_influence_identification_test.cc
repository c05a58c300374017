// axes.N.input_influence: identify in the learner: the reference and the probe repetition, the
// estimate against the plant's own C_iB_i, learning from the reference afterwards, a held probe,
// an input that does not reach the output, and the memory across a restart.
#include "dlc/learning/input_influence_identification.h"

#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dlc/common/text_format.h"
#include "dlc/learning/axis_learner.h"
#include "dlc/learning/axis_memory.h"
#include "dlc/scenario/process_config.h"
#include "dlc/storage/record_format.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

using ::testing::HasSubstr;

// x(k+1) = a x(k) + b u(k) + w, y = c x, x(0) = x0: C B = c b, and a repetitive disturbance w
// and a non-zero start, so that y(1) is not C B u(0) alone.
// With `noise` > 0, each measurement adds Gaussian noise of that standard deviation.
struct ScalarPlant {
  double a = 0.9, b = 1.0, c = 0.1, w = 0.03, x0 = 0.2;
  double noise = 0.0;
  mutable std::mt19937_64 random{7};

  void Run(AxisLearner& learner) const {
    std::normal_distribution<double> gauss(0.0, 1.0);
    const auto measure = [&](double x) {
      return c * x + (noise > 0.0 ? noise * gauss(random) : 0.0);
    };
    double x = x0;
    learner.RecordOutput(0, measure(x));
    for (int k = 0; k < learner.steps(); ++k) {
      x = a * x + b * learner.Input(k) + w;
      learner.RecordOutput(k + 1, measure(x));
    }
  }
};

AxisConfig Config(std::optional<double> input_influence, bool identify,
                  std::optional<double> probe = std::nullopt) {
  AxisConfig config;
  config.axis = 1;
  config.sample_time = 0.02;
  config.duration = 0.4;  // p = 20
  config.spec.trajectory = Trajectory::Shape("s1");
  config.spec.input_influence = input_influence;
  config.spec.identify_input_influence = identify;
  config.spec.probe = probe;
  config.learning.rule = LearningRule::kAlternating;
  config.learning.initial_input = InitialInput::kDesired;
  return config;
}

TEST(InputInfluenceIdentification, ProbesThenLearnsFromTheReference) {
  const ScalarPlant plant;
  AxisLearner learner = MakeAxisLearner(Config(std::nullopt, true, 0.5));
  const Eigen::VectorXd u1 = learner.memory().input;

  plant.Run(learner);
  const AxisRepetitionReport first = learner.FinishRepetition();
  EXPECT_FALSE(learner.identified_last());
  EXPECT_EQ(learner.IdentificationLine(), "");
  // Repetition 2 plays u¹ with the probe on u(0) alone.
  Eigen::VectorXd probed = u1;
  probed(0) += 0.5;
  EXPECT_EQ(learner.memory().input, probed);
  ASSERT_TRUE(learner.memory().identification.has_value());
  EXPECT_EQ(learner.memory().identification->repetitions(), 1);

  plant.Run(learner);
  learner.FinishRepetition();
  ASSERT_TRUE(learner.identified_last());
  const InputInfluenceIdentification& found = *learner.memory().identification;
  ASSERT_TRUE(found.identified());
  EXPECT_EQ(found.repetitions(), 2);
  // The plant's C B = c b, found to the stated resolution (which is a few ulps).
  EXPECT_NEAR(found.estimate(), plant.c * plant.b, found.uncertainty());
  EXPECT_GT(found.uncertainty(), 0.0);
  EXPECT_LT(found.uncertainty(), 1e-15);

  // It learns from the reference: the input is u¹ + L e¹ with the law of the estimate, bit for
  // bit what a learner given that C_iB_i has after repetition 1.
  AxisLearner given = MakeAxisLearner(Config(found.estimate(), false));
  plant.Run(given);
  given.FinishRepetition();
  EXPECT_EQ(learner.memory().input, given.memory().input);
  EXPECT_EQ(learner.memory().completed_repetitions, 2);
  EXPECT_EQ(first.input, u1);

  // The gain the rule derives from it, printed once.
  const std::string line = learner.IdentificationLine();
  EXPECT_THAT(line, HasSubstr("axis 1: estimated C_1B_1 = 0.1 ± "));
  EXPECT_THAT(line, HasSubstr("in 2 repetitions, 1 spent (probe 0.5 on u(0)), to be refined "
                              "after 3 learning updates; gain 3.4 (rule alternating)"));
  plant.Run(learner);
  learner.FinishRepetition();
  EXPECT_FALSE(learner.identified_last());
}

// The refinement: after 3 updates, the two repetitions after the next play its u(0) ± δ/1024
// in place of u(0)'s learning step (every other sample learns), and their central difference
// makes the law again.
TEST(InputInfluenceIdentification, RefinesWithSmallProbesAfterThreeUpdates) {
  const ScalarPlant plant;
  AxisLearner learner = MakeAxisLearner(Config(std::nullopt, true, 0.5));
  for (int j = 1; j <= 4; ++j) {
    plant.Run(learner);
    learner.FinishRepetition();
    EXPECT_EQ(learner.identified_last(), j == 2) << j;
  }
  const double base = learner.memory().input(0);  // u⁵(0) as applied
  plant.Run(learner);  // repetition 5, the refinement's base
  // What a learner given the first estimate learns from it.
  AxisLearner given = MakeAxisLearner(Config(learner.memory().identification->estimate(), false));
  given.Restore([&] {
    AxisMemory memory = learner.memory();
    memory.identification.reset();
    return memory;
  }());
  plant.Run(given);
  given.FinishRepetition();
  learner.FinishRepetition();
  EXPECT_EQ(learner.memory().input(0), base + 0.5 / 1024);
  EXPECT_EQ(learner.memory().input.tail(19), given.memory().input.tail(19));
  plant.Run(learner);  // repetition 6: + δ₂
  learner.FinishRepetition();
  EXPECT_FALSE(learner.identified_last());
  EXPECT_EQ(learner.memory().input(0), base - 0.5 / 1024);
  plant.Run(learner);  // repetition 7: − δ₂
  learner.FinishRepetition();
  ASSERT_TRUE(learner.identified_last());
  const InputInfluenceIdentification& found = *learner.memory().identification;
  EXPECT_TRUE(found.done());
  EXPECT_EQ(found.repetitions(), 7);
  EXPECT_EQ(found.spent(), 1);
  EXPECT_EQ(found.noise(), 0.0);
  EXPECT_NEAR(found.estimate(), plant.c * plant.b, found.uncertainty());
  EXPECT_LT(found.uncertainty(), 1e-12);
  EXPECT_THAT(learner.IdentificationLine(), HasSubstr("axis 1: identified C_1B_1 = 0.1 ± "));
  EXPECT_THAT(learner.IdentificationLine(),
              HasSubstr(" in 7 repetitions, 1 spent (probe 0.5 on u(0)), refined in repetitions "
                        "6-7 by probes ±0.000488; gain 3.4 (rule alternating)"));
}

// A refining probe the plant held (its u(0) is the base's) measured nothing: played again.
TEST(InputInfluenceIdentification, AHeldRefiningProbeIsPlayedAgain) {
  const ScalarPlant plant;
  AxisLearner learner = MakeAxisLearner(Config(std::nullopt, true, 0.5));
  for (int j = 1; j <= 5; ++j) {
    plant.Run(learner);
    learner.FinishRepetition();
  }
  const double up = learner.memory().input(0);  // the base's u(0) + δ₂
  const double base = up - 0.5 / 1024;
  Eigen::VectorXd held = learner.memory().input;
  held(0) = base;
  plant.Run(learner);
  learner.RecordAppliedInput(held);
  learner.FinishRepetition();
  EXPECT_EQ(learner.memory().input(0), up);
  plant.Run(learner);
  learner.FinishRepetition();
  EXPECT_EQ(learner.memory().input(0), base - 0.5 / 1024);
  plant.Run(learner);
  learner.FinishRepetition();
  const InputInfluenceIdentification& found = *learner.memory().identification;
  ASSERT_TRUE(found.done());
  EXPECT_EQ(found.repetitions(), 8);
  EXPECT_NEAR(found.estimate(), plant.c * plant.b, found.uncertainty());
}

// Under noise, a repeated reference whose u(0) the plant held is played again; the noise then
// comes from the samples whose inputs so far were the reference's.
TEST(InputInfluenceIdentification, AHeldRepeatedReferenceIsPlayedAgain) {
  ScalarPlant plant;
  plant.noise = 0.01;
  AxisLearner learner = MakeAxisLearner(Config(std::nullopt, true, 5.0));
  const Eigen::VectorXd u1 = learner.memory().input;
  plant.Run(learner);
  learner.FinishRepetition();
  plant.Run(learner);
  learner.FinishRepetition();  // the probe
  Eigen::VectorXd held = u1;
  held(0) += 5.0;  // u(0) held at the probe's
  plant.Run(learner);
  learner.RecordAppliedInput(held);
  learner.FinishRepetition();
  EXPECT_FALSE(learner.memory().identification->identified());
  EXPECT_EQ(learner.memory().input, u1);
  plant.Run(learner);
  learner.FinishRepetition();
  const InputInfluenceIdentification& found = *learner.memory().identification;
  ASSERT_TRUE(found.identified());
  EXPECT_EQ(found.repetitions(), 4);
  EXPECT_EQ(found.spent(), 3);
  EXPECT_NEAR(found.estimate(), plant.c * plant.b, found.uncertainty());
}

// Under measurement noise the reference is played again; the noise it shows is in the
// uncertainty, so that an estimate of the wrong sign cannot come out: the probe too small for
// the noise stops the run naming axes.N.probe, one large enough gives C B within it.
TEST(InputInfluenceIdentification, UnderNoiseTheWrongSignIsImpossible) {
  // σ = 0.01; the probe 0.05 moves y(1) by 0.005 (half of σ: the bare ratio has the wrong sign
  // about a third of the time), 0.7 by 0.07 (near the threshold: some pass, some stop).
  for (double probe : {0.05, 0.7}) {
    int refused = 0, passed = 0, raw_wrong_sign = 0;
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
      ScalarPlant plant;
      plant.noise = 0.01;
      plant.random.seed(seed);
      AxisConfig config = Config(std::nullopt, true, probe);
      config.source = "s.yaml";
      AxisLearner learner = MakeAxisLearner(config);
      const Eigen::VectorXd u1 = learner.memory().input;
      plant.Run(learner);
      const AxisRepetitionReport first = learner.FinishRepetition();
      plant.Run(learner);
      const AxisRepetitionReport second = learner.FinishRepetition();
      // y(0) differed: the reference again, not yet an estimate.
      EXPECT_EQ(learner.memory().input, u1);
      EXPECT_FALSE(learner.memory().identification->identified());
      if ((second.output(1) - first.output(1)) / probe < 0.0) ++raw_wrong_sign;
      plant.Run(learner);
      try {
        learner.FinishRepetition();
        ++passed;
        // Let through only when known to half its value: of the right sign.
        ASSERT_TRUE(learner.memory().identification->identified());
        EXPECT_GT(learner.memory().identification->estimate(), 0.0) << seed;
      } catch (const std::runtime_error& e) {
        ++refused;
        EXPECT_THAT(e.what(), HasSubstr("s.yaml: axes.1.probe: identify cannot tell C_iB_i from "
                                        "the measurement noise: the probe " +
                                        FormatNumber(probe) + " on u(0) moved y(1) by "));
        EXPECT_THAT(e.what(), HasSubstr("set it so that C_iB_i times the probe exceeds"));
      }
    }
    EXPECT_GT(refused, 0) << probe;
    if (probe == 0.05) EXPECT_GT(raw_wrong_sign, 5);  // what the refusal prevents
    if (probe == 0.7) EXPECT_GT(passed, 0);
  }
  ScalarPlant plant;
  plant.noise = 0.01;
  AxisLearner learner = MakeAxisLearner(Config(std::nullopt, true, 5.0));
  for (int j = 1; j <= 3; ++j) {
    plant.Run(learner);
    learner.FinishRepetition();
  }
  const InputInfluenceIdentification& found = *learner.memory().identification;
  ASSERT_TRUE(found.identified());
  EXPECT_EQ(found.spent(), 2);
  EXPECT_GT(found.noise(), 0.005);  // σ from 21 samples
  EXPECT_LT(found.noise(), 0.015);
  EXPECT_NEAR(found.estimate(), plant.c * plant.b, found.uncertainty());
  // 3σ √1.5 / δ, beside a resolution of ulps.
  EXPECT_NEAR(found.uncertainty(), 3.0 * found.noise() * std::sqrt(1.5) / 5.0, 1e-12);
  // The refining probe grows so that the noise leaves at most 2 % of the estimate.
  for (int j = 4; j <= 8; ++j) {
    plant.Run(learner);
    learner.FinishRepetition();
  }
  ASSERT_TRUE(found.done());
  EXPECT_NEAR(found.estimate(), plant.c * plant.b, found.uncertainty());
  EXPECT_LT(found.uncertainty(), 0.03 * found.estimate());
}

TEST(InputInfluenceIdentification, AHeldProbeIsPlayedAgain) {
  const ScalarPlant plant;
  AxisLearner learner = MakeAxisLearner(Config(std::nullopt, true));
  const Eigen::VectorXd u1 = learner.memory().input;
  plant.Run(learner);
  learner.FinishRepetition();
  // The plant held u(0) (realtime): the applied input is the reference's; nothing was probed.
  plant.Run(learner);
  learner.RecordAppliedInput(u1);
  learner.FinishRepetition();
  EXPECT_FALSE(learner.memory().identification->identified());
  EXPECT_EQ(learner.memory().input(0), u1(0) + AxisSpec::kDefaultProbe);
  plant.Run(learner);
  learner.FinishRepetition();
  ASSERT_TRUE(learner.memory().identification->identified());
  EXPECT_EQ(learner.memory().identification->repetitions(), 3);
}

TEST(InputInfluenceIdentification, AnInputThatDoesNotReachTheOutputIsNamed) {
  ScalarPlant plant;
  plant.b = 0.0;
  AxisConfig config = Config(std::nullopt, true);
  config.source = "s.yaml";
  AxisLearner learner = MakeAxisLearner(config);
  plant.Run(learner);
  learner.FinishRepetition();
  plant.Run(learner);
  try {
    learner.FinishRepetition();
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("s.yaml: axes.1.input_influence: identify found no "
                                    "influence of u(0) on y(1)"));
  }
}

TEST(InputInfluenceIdentification, ARestartedLearnerContinuesBitForBit) {
  const ScalarPlant plant;
  const AxisConfig config = Config(std::nullopt, true, 0.25);
  AxisLearner uninterrupted = MakeAxisLearner(config);
  std::vector<AxisMemory> memories;  // after each repetition
  for (int j = 1; j <= 8; ++j) {
    plant.Run(uninterrupted);
    uninterrupted.FinishRepetition();
    memories.push_back(uninterrupted.memory());
  }
  const test::FreshDir dir("identify_restart");
  // Killed after the reference (mid-identification), after the probe, while learning, and
  // with the refining probe under way.
  for (int killed_after : {1, 2, 4, 5, 6, 7}) {
    const std::string path = (dir / ("m" + std::to_string(killed_after))).string();
    memories[killed_after - 1].Save(path);
    const std::optional<AxisMemory> saved = AxisMemory::Load(path);
    ASSERT_TRUE(saved.has_value());
    EXPECT_TRUE(*saved == memories[killed_after - 1]);
    AxisLearner restarted = MakeAxisLearner(config);
    restarted.Restore(*saved);
    for (int j = killed_after + 1; j <= 8; ++j) {
      plant.Run(restarted);
      restarted.FinishRepetition();
      EXPECT_EQ(restarted.identified_last(), j == 2 || j == 7);
      EXPECT_TRUE(restarted.memory() == memories[j - 1])
          << "killed after " << killed_after << ", repetition " << j;
    }
    EXPECT_EQ(restarted.IdentificationLine(), uninterrupted.IdentificationLine());
  }
  // The reference is let go once identified: the memory holds the estimate, not 2p numbers.
  EXPECT_TRUE(memories[1].identification->identified());
}

TEST(InputInfluenceIdentification, AMemoryOfTheOtherKindIsRefused) {
  const ScalarPlant plant;
  AxisLearner identifying = MakeAxisLearner(Config(std::nullopt, true));
  AxisLearner given = MakeAxisLearner(Config(0.1, false));
  plant.Run(identifying);
  identifying.FinishRepetition();
  plant.Run(given);
  given.FinishRepetition();
  try {
    given.Restore(identifying.memory());
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("saved memory identifies C_iB_i, this learner is given it"));
  }
  EXPECT_THROW(identifying.Restore(given.memory()), std::invalid_argument);
  EXPECT_FALSE(given.memory().identification.has_value());
}

TEST(InputInfluenceIdentification, ARecordOfAnotherLengthIsRefused) {
  const ScalarPlant plant;
  AxisLearner learner = MakeAxisLearner(Config(std::nullopt, true));
  plant.Run(learner);
  learner.FinishRepetition();  // mid-identification: the reference (p = 20) is kept
  RecordWriter writer;
  learner.memory().identification->AppendTo(writer);
  RecordReader fits(writer.text(), [](const std::string& problem) {
    throw std::runtime_error(problem);
  });
  EXPECT_TRUE(InputInfluenceIdentification::ReadFrom(fits, 20) ==
              *learner.memory().identification);
  RecordReader other_p(writer.text(), [](const std::string& problem) {
    throw std::runtime_error(problem);
  });
  try {
    InputInfluenceIdentification::ReadFrom(other_p, 19);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("reference_outputs has 21 entries, expected 20"));
  }
}

}  // namespace
}  // namespace dlc
