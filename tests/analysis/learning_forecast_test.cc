// The guard printed before a run (dlc/analysis/learning_forecast.h, dlc/study/study.h ForecastStudy): its
// spectral radius and σ_max against the dense lifted analysis (AnalyzeLifted builds E entry by
// entry and takes a full SVD), and the key it blames against models built so that the cause
// is known: an axis's own gain, the eigenvalue, a wrong input_influence, a learning column,
// the coupling.
#include "dlc/analysis/learning_forecast.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/learning/learning_law.h"
#include "dlc/study/chain_scenario.h"
#include "dlc/study/study.h"
#include "dlc/analysis/lifted_analysis.h"
#include "dlc/scenario/process_config.h"
#include "dlc/scenario/scenario.h"

namespace dlc {
namespace {

const std::string kScenarios = std::string(DLC_SOURCE_DIR) + "/scenarios/";

struct Forecasts {
  LearningForecast guard;
  LiftedAnalysis dense;
};

Forecasts Both(const Scenario& loaded) {
  const PreparedStudy study = PrepareStudy(loaded, RefuseUnstable::kNever);
  return {ForecastStudy(study.scenario, *study.plant),
          AnalyzeScenario(study.scenario, *study.plant, LiftedMethod::kDense)};
}

Forecasts Both(const std::string& file, const std::vector<std::string>& overrides) {
  return Both(LoadScenario(kScenarios + file, overrides));
}

// The 4-axis chain of `dlc scenario chain --axes 4` (the issue's), written: its path.
std::string ChainFile() {
  ChainScenarioOptions options;
  options.axes = 4;
  const std::string path = ::testing::TempDir() + "/forecast_chain4.yaml";
  std::FILE* file = std::fopen(path.c_str(), "w");
  const std::string text = ChainScenarioText(options);
  std::fwrite(text.data(), 1, text.size(), file);
  std::fclose(file);
  return path;
}

Scenario Chain(const std::vector<std::string>& overrides) {
  return LoadScenario(ChainFile(), overrides);
}

void ExpectAgreesWithDense(const Forecasts& f, const std::string& name) {
  EXPECT_NEAR(f.guard.spectral_radius, f.dense.spectral_radius, 1e-12) << name;
  ASSERT_TRUE(f.guard.has_max_singular_value) << name;
  EXPECT_TRUE(f.guard.max_singular_value_settled) << name;
  // Lanczos to 1e-6 relative (the guard's tolerance), against the full SVD.
  EXPECT_NEAR(f.guard.max_singular_value / f.dense.max_singular_value, 1.0, 1e-5) << name;
}

TEST(LearningForecastTest, RadiusAndSingularValueAreTheDenseAnalysis) {
  for (const auto& [file, overrides] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"example1.yaml", {}},
           {"example1.yaml", {"plant.coupling=5"}},
           {"example1.yaml", {"learning.eigenvalue=1.5"}},
           {"example1.yaml", {"learning.rule=integral"}},
           {"example2.yaml", {"plant.model=linearized"}},
           {"three_axis_chain.yaml", {}},
       }) {
    ExpectAgreesWithDense(Both(file, overrides), file);
  }
  ExpectAgreesWithDense(Both(Chain({"axes.0.gain=20"})), "chain4 axes.0.gain=20");
}

TEST(LearningForecastTest, ConvergingLearningHasNoWarning) {
  const Forecasts f = Both("example1.yaml", {});
  EXPECT_FALSE(f.guard.diverges());
  EXPECT_EQ(ForecastWarning(f.guard), "");
  EXPECT_EQ(ForecastLine(f.guard).rfind("predicted by the lifted analysis: spectral radius 0.66 "
                                        "< 1: learning converges; σ_max ",
                                        0),
            0u)
      << ForecastLine(f.guard);
}

TEST(LearningForecastTest, AnAxisGainNamesThatAxisGainNotTheEigenvalue) {
  // The chain: axis 0's gain 20 against C_0B_0 = 0.15 gives |1 - 3| = 2.
  const Forecasts f = Both(Chain({"axes.0.gain=20"}));
  ASSERT_TRUE(f.guard.diverges());
  EXPECT_NEAR(f.guard.spectral_radius, 2.0, 1e-12);
  EXPECT_EQ(f.guard.divergence.key, "axes.0.gain");
  const std::string warning = ForecastWarning(f.guard);
  EXPECT_EQ(warning.rfind("warning: learning will diverge: spectral radius 2 >= 1 because of "
                          "axes.0.gain (axis 0's own loop max_k |1 - C_0B_0(k) L_0(k,k)| = 2); "
                          "choose axes.0.gain between 0 and 2/C_0B_0 = 13.33",
                          0),
            0u)
      << warning;
  EXPECT_EQ(warning.find("learning.eigenvalue 0.66"), std::string::npos) << warning;
  EXPECT_EQ(warning.find('\n'), std::string::npos) << "one line";
  // The gain of axis 2 instead: that axis is named.
  EXPECT_EQ(Both(Chain({"axes.2.gain=40"})).guard.divergence.key, "axes.2.gain");
}

TEST(LearningForecastTest, TheEigenvalueIsNamedWhenItIsTheCause) {
  const Forecasts f = Both("example1.yaml", {"learning.eigenvalue=1.5"});
  ASSERT_TRUE(f.guard.diverges());
  EXPECT_EQ(f.guard.divergence.key, "learning.eigenvalue");
  EXPECT_NE(ForecastWarning(f.guard).find("choose an eigenvalue with |λ| < 1"), std::string::npos)
      << ForecastWarning(f.guard);
}

TEST(LearningForecastTest, AWrongInputInfluenceIsNamed) {
  // φ_1 = 0.34 / 0.01 = 34 against the plant's C_1B_1 = 0.077: |1 - 2.6| = 1.6.
  const Forecasts f = Both("example1.yaml", {"axes.1.input_influence=0.01"});
  ASSERT_TRUE(f.guard.diverges());
  EXPECT_EQ(f.guard.divergence.key, "axes.1.input_influence");
  // The same value as the plant's is no cause: the eigenvalue is.
  EXPECT_EQ(Both("example1.yaml", {"axes.1.input_influence=0.077", "learning.eigenvalue=-1.2"})
                .guard.divergence.key,
            "learning.eigenvalue");
}

TEST(LearningForecastTest, ALearningColumnIsNamed) {
  std::string column = "[";
  for (int k = 0; k < 50; ++k) column += (k == 0 ? "30" : ", 0");
  column += "]";
  const Forecasts f = Both("example1.yaml", {"learning.rule=matrix",
                                             "axes.0.learning_column=" + column,
                                             "axes.1.learning_column=" + column});
  ASSERT_TRUE(f.guard.diverges());  // |1 - 0.099 · 30| = 1.97
  EXPECT_EQ(f.guard.divergence.key, "axes.0.learning_column");
}

// A model without dynamics (A = 0): E is block-diagonal, I − C B Λ per step, so the figures are
// those of one 2×2 matrix.
SampledLinearModel Static(const Eigen::Matrix2d& cb) {
  SampledLinearModel model;
  for (int k = 0; k < 6; ++k) {
    model.A.push_back(Eigen::Matrix2d::Zero());
    model.B.push_back(cb);
  }
  model.C = Eigen::Matrix2d::Identity();
  return model;
}

LearningKeys Keys() {
  return {{{"axes.0.gain", "fix 0"}, {"axes.1.gain", "fix 1"}}, {"plant.coupling", "weaken it"}};
}

TEST(LearningForecastTest, CouplingIsNamedWhenEveryAxisAloneConverges) {
  // I − C B = [[0.5, −0.9], [−0.9, 0.5]]: each axis alone 0.5, together 0.5 + 0.9 = 1.4.
  Eigen::Matrix2d cb;
  cb << 0.5, 0.9, 0.9, 0.5;
  const SampledLinearModel model = Static(cb);
  const std::vector<Eigen::MatrixXd> learning(2, Eigen::MatrixXd::Identity(6, 6));
  const LearningForecast f = ForecastLearning(
      model, {DenseLearningOperator(learning[0]), DenseLearningOperator(learning[1])}, Keys());
  const LiftedAnalysis dense = AnalyzeLifted(model, learning);
  EXPECT_NEAR(f.spectral_radius, 1.4, 1e-12);
  EXPECT_NEAR(f.spectral_radius, dense.spectral_radius, 1e-12);
  EXPECT_EQ(f.divergence.key, "plant.coupling");
  EXPECT_NE(ForecastWarning(f).find("weaken it"), std::string::npos);
}

TEST(LearningForecastTest, TransientGrowthNamesItsCause) {
  // I − C B = [[0.5, −1.2], [0, 0.5]]: ρ = 0.5, σ_max = (1.2 + √(1.44 + 1)) / 2, each axis 0.5.
  Eigen::Matrix2d cb;
  cb << 0.5, 1.2, 0.0, 0.5;
  const SampledLinearModel model = Static(cb);
  const std::vector<Eigen::MatrixXd> learning(2, Eigen::MatrixXd::Identity(6, 6));
  const LearningForecast f = ForecastLearning(
      model, {DenseLearningOperator(learning[0]), DenseLearningOperator(learning[1])}, Keys());
  EXPECT_FALSE(f.diverges());
  EXPECT_NEAR(f.max_singular_value, (1.2 + std::sqrt(2.44)) / 2, 1e-6);
  EXPECT_NEAR(f.max_singular_value, AnalyzeLifted(model, learning).max_singular_value, 1e-6);
  ASSERT_TRUE(f.may_grow());
  EXPECT_EQ(f.growth.key, "plant.coupling");
  EXPECT_EQ(ForecastWarning(f), "") << "a transient is no divergence";
  EXPECT_NE(ForecastLine(f).find(">= 1: |e| may grow before it decays"), std::string::npos)
      << ForecastLine(f);
  // Example 1's own loops (the alternating rule) make its transient: named by axis.
  const Forecasts example1 = Both("example1.yaml", {});
  ASSERT_TRUE(example1.guard.may_grow());
  EXPECT_EQ(example1.guard.growth.key, "learning.eigenvalue");
  EXPECT_NE(ForecastLine(example1.guard).find("axis 0's own loop σ_max"), std::string::npos)
      << ForecastLine(example1.guard);
}

TEST(LearningForecastTest, RefuseUnstableNamesTheKeyThatCausesIt) {
  // The issue: learning.refuse_unstable with axes.0.gain 20 blamed learning.eigenvalue (0.66).
  Scenario chain = Chain({"axes.0.gain=20", "learning.refuse_unstable=true"});
  try {
    PrepareStudy(chain);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(": axes.0.gain: learning diverges (spectral radius 2 >= 1): axis 0's "
                           "own loop"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("or set learning.refuse_unstable=false"), std::string::npos) << message;
    EXPECT_EQ(message.find("learning.eigenvalue:"), std::string::npos) << message;
  }
}

// The guard must not delay a long run: beyond kForecastSingularValueSize only ρ (O(p)), and
// the line says what was left out.
TEST(LearningForecastTest, ALongRunGetsTheRadiusAndNoSingularValue) {
  const PreparedStudy study = PrepareStudy(
      LoadScenario(kScenarios + "example1.yaml", {"sample_time=0.0001"}), RefuseUnstable::kNever);
  const LearningForecast f = ForecastStudy(study.scenario, *study.plant);  // p·m = 20000
  EXPECT_TRUE(f.has_max_singular_value);
  const PreparedStudy longer = PrepareStudy(
      LoadScenario(kScenarios + "example1.yaml", {"sample_time=0.00005", "axes.0.gain=30"}),
      RefuseUnstable::kNever);
  const LearningForecast g = ForecastStudy(longer.scenario, *longer.plant);
  EXPECT_FALSE(g.has_max_singular_value);
  EXPECT_EQ(g.skipped_size, 40000);
  EXPECT_EQ(g.divergence.key, "axes.0.gain") << "ρ and its cause at any p";
  EXPECT_NE(ForecastLine(g).find("; σ_max not computed at p·m = 40000 (dlc analyze --method "
                                 "matrix-free computes it)"),
            std::string::npos)
      << ForecastLine(g);
}

// The coordinator knows nothing of the plant: dlc split gives it the forecast's two lines.
TEST(LearningForecastTest, TheSplitGivesTheCoordinatorTheForecast) {
  const std::string path = ChainFile();
  const std::vector<std::string> overrides = {"axes.0.gain=20"};
  const PreparedStudy study = PrepareStudy(LoadScenario(path, overrides), RefuseUnstable::kNever);
  const LearningForecast forecast = ForecastStudy(study.scenario, *study.plant);
  const std::string dir = ::testing::TempDir() + "/forecast_split";
  const CoordinatorConfig given = LoadCoordinatorConfig(
      WriteSplit(path, overrides, study.scenario, dir, forecast).coordinator);
  EXPECT_EQ(given.forecast, ForecastLine(forecast));
  EXPECT_EQ(given.forecast_warning, ForecastWarning(forecast));
  EXPECT_NE(given.forecast_warning.find("axes.0.gain"), std::string::npos);
  const CoordinatorConfig none =
      LoadCoordinatorConfig(WriteSplit(path, overrides, study.scenario, dir).coordinator);
  EXPECT_EQ(none.forecast, "");
  EXPECT_EQ(none.forecast_warning, "");
}

}  // namespace
}  // namespace dlc
