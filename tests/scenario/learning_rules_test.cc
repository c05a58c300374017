// The learning rule registry of core (dlc/scenario/learning_rules.h) names every rule once, and the
// agents' table of laws (dlc/learning/learning_law.h) builds exactly those rules.
#include "dlc/scenario/learning_rules.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "dlc/learning/learning_law.h"
#include "dlc/scenario/scenario_schema.h"

namespace dlc {
namespace {

using ::testing::HasSubstr;

TEST(LearningRulesTest, EveryRuleRoundTripsThroughItsName) {
  std::set<std::string> names;
  for (const LearningRuleDescriptor& rule : LearningRules()) {
    EXPECT_TRUE(names.insert(rule.name).second) << "two rules named " << rule.name;
    EXPECT_EQ(ParseLearningRule(rule.name), rule.rule);
    EXPECT_EQ(ToString(rule.rule), rule.name);
    EXPECT_EQ(&LearningRuleOf(rule.rule), &rule);
  }
  EXPECT_EQ(LearningRuleNames(), (std::vector<std::string>{"integral", "alternating",
                                                           "alternating_eigenvalue", "matrix"}));
  EXPECT_THROW(LearningRuleOf(static_cast<LearningRule>(99)), std::logic_error);
}

TEST(LearningRulesTest, OnlyTheMatrixRuleDoesWithoutInputInfluence) {
  EXPECT_TRUE(NeedsInputInfluence(LearningRule::kIntegral));
  EXPECT_TRUE(NeedsInputInfluence(LearningRule::kAlternating));
  EXPECT_TRUE(NeedsInputInfluence(LearningRule::kAlternatingEigenvalue));
  EXPECT_FALSE(NeedsInputInfluence(LearningRule::kMatrix));
  EXPECT_NE(LearningRuleOf(LearningRule::kMatrix).check, nullptr);  // sizes against p
}

TEST(LearningRulesTest, TheAxisKeysOfTheSchemaAreTheTrajectoryLabelAndRulesKeys) {
  // The trajectory's keys, the axis's label (name and unit on plots and progress lines), its
  // Q-filter, then each rule's own, then the identification's probe (input_influence: identify).
  std::vector<std::string> expected = {"trajectory", "offset", "scale", "trajectory_csv",
                                       "name", "unit", "q_filter"};
  for (const LearningRuleDescriptor& rule : LearningRules()) {
    for (const std::string& key : rule.axis_keys) {
      if (std::find(expected.begin(), expected.end(), key) == expected.end()) {
        expected.push_back(key);
      }
    }
  }
  expected.push_back("probe");
  ASSERT_NE(MapKeys("axes.#"), nullptr);
  EXPECT_EQ(*MapKeys("axes.#"), expected);
  // The order "known keys here" lists them in, as before the rules owned them.
  EXPECT_EQ(expected, (std::vector<std::string>{"trajectory", "offset", "scale", "trajectory_csv",
                                                "name", "unit", "q_filter", "input_influence",
                                                "gain", "learning_matrix", "learning_column",
                                                "probe"}));
}

TEST(LearningRulesTest, EveryRuleHasALawAndEveryLawARule) {
  EXPECT_TRUE(LearningRulesWithoutLaw(BuiltinLearningLawFactories()).empty());
  const std::vector<std::string> names = LearningRuleNames();
  for (const auto& [name, factory] : BuiltinLearningLawFactories()) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
}

TEST(LearningRulesTest, ARuleWithoutALawIsRefused) {
  LearningLawFactories without_matrix = BuiltinLearningLawFactories();
  without_matrix.erase("matrix");
  EXPECT_EQ(LearningRulesWithoutLaw(without_matrix), (std::vector<std::string>{"matrix"}));
  Scenario scenario;
  scenario.source = "s.yaml";
  scenario.learning.rule = LearningRule::kMatrix;
  scenario.axes.resize(1);
  scenario.axes[0].learning_column = Eigen::VectorXd::Ones(scenario.steps());
  EXPECT_EQ(MakeLearningLaw(scenario, 0).matrix()(0, 0), 1.0);  // the builtin table builds it
  try {
    MakeLearningLaw(scenario, 0, without_matrix);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("s.yaml: learning.rule: matrix has no learning law"));
  }
}

}  // namespace
}  // namespace dlc
