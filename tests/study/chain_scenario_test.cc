// `dlc scenario chain`'s generator against independent truth: the file it writes loads with the
// scenario loader for N = 2..32 and every order, the plant built from it has the steady-state
// gains the options promise (C (I - A)^-1 B, from the plant's own model), and the lifted
// analysis of a small chain has the spectral radius Result 1 gives (|λ|).

#include "dlc/study/chain_scenario.h"

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "dlc/study/study.h"
#include "dlc/scenario/scenario.h"
#include "dlc/plants/plant.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

using test::FreshDir;

Scenario LoadGenerated(const ChainScenarioOptions& options, const FreshDir& dir) {
  const std::string path = (dir / ("chain_" + std::to_string(options.axes) + ".yaml")).string();
  std::ofstream(path) << ChainScenarioText(options);
  return LoadScenario(path);
}

Eigen::MatrixXd SteadyStateGain(const SampledLinearModel& model) {
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(model.num_states(), model.num_states());
  return model.C * (identity - model.A.front()).partialPivLu().solve(model.B.front());
}

TEST(ChainScenarioTest, LoadsWithNAxesAndTheLinksSteadyStateGains) {
  const FreshDir dir("chain_scenario_loads");
  for (ChainOrder order : {ChainOrder::kFirst, ChainOrder::kSecond, ChainOrder::kMixed}) {
    for (int n = 2; n <= 32; ++n) {
      SCOPED_TRACE("order " + ToString(order) + ", N = " + std::to_string(n));
      ChainScenarioOptions options;
      options.axes = n;
      options.order = order;
      options.coupling = 0.4;
      const Scenario scenario = LoadGenerated(options, dir);
      ASSERT_EQ(scenario.num_axes(), n);
      ASSERT_EQ(static_cast<int>(scenario.plant.lti.subsystems.size()), n);
      EXPECT_EQ(scenario.repetitions, options.repetitions);
      EXPECT_EQ(scenario.learning.rule, LearningRule::kAlternating);
      EXPECT_EQ(scenario.learning.eigenvalue, options.eigenvalue);

      // The plant assembled from the file: unit gain on the diagonal, coupling^(j - i) from
      // axis j's input to axis i's output upstream of it (j > i), nothing downstream.
      const SampledLinearModel model = MakePlant(scenario)->Linearize(OutputKind::kPosition);
      const Eigen::MatrixXd gain = SteadyStateGain(model);
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          const double expected = j >= i ? std::pow(options.coupling, j - i) : 0.0;
          EXPECT_NEAR(gain(i, j), expected, 1e-9) << "input " << j << " to output " << i;
        }
      }
      // Stable for any coupling: the coupling is strictly upstream, so A's eigenvalues are the
      // subsystems' poles.
      EXPECT_LT(model.A.front().eigenvalues().cwiseAbs().maxCoeff(), 1.0);
    }
  }
}

TEST(ChainScenarioTest, SpectralRadiusIsTheEigenvalueAndTheStudyFollowsTheLiftedSystem) {
  const FreshDir dir("chain_scenario_lifted");
  ChainScenarioOptions options;
  options.axes = 4;
  options.eigenvalue = 0.5;
  options.repetitions = 30;
  Scenario scenario = LoadGenerated(options, dir);
  const std::unique_ptr<Plant> plant = MakePlant(scenario);
  ResolveInputInfluences(scenario, *plant);
  const LiftedAnalysis analysis = AnalyzeScenario(scenario, *plant);
  // Result 1: a lower-triangular decentralized law with 1 - φ_i C_iB_i = λ on every axis.
  EXPECT_NEAR(analysis.spectral_radius, options.eigenvalue, 1e-12);

  // The whole run against the lifted prediction e^j = E^j e^0, repetition by repetition.
  const RunRecord record = RunInProcessStudy(scenario);
  ASSERT_EQ(static_cast<int>(record.repetitions.size()), options.repetitions);
  const int m = options.axes, p = scenario.steps();
  auto lifted = [&](int repetition) {
    Eigen::VectorXd e(p * m);
    for (int i = 0; i < m; ++i) {
      const AxisRepetitionReport& report = record.repetitions[repetition][i];
      for (int k = 0; k < p; ++k) e(k * m + i) = report.desired(k + 1) - report.output(k + 1);
    }
    return e;
  };
  Eigen::VectorXd predicted = lifted(0);
  for (int j = 1; j < options.repetitions; ++j) {
    predicted = analysis.E * predicted;
    const Eigen::VectorXd simulated = lifted(j);
    EXPECT_LE((simulated - predicted).norm(), 1e-9 * lifted(0).norm()) << "repetition " << j + 1;
  }
  // Converged as predicted: the last error is what E^(J-1) leaves of the first.
  EXPECT_LT(lifted(options.repetitions - 1).norm(), 1e-3 * lifted(0).norm());
}

TEST(ChainScenarioTest, RefusesOptionsOutOfRangeNamingThem) {
  auto message = [](ChainScenarioOptions options) {
    try {
      ChainScenario(options);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  ChainScenarioOptions options;
  options.axes = 0;
  EXPECT_EQ(message(options).rfind("--axes: must be >= 1 (got 0)", 0), 0u) << message(options);
  options = {};
  options.coupling = 1.0;
  EXPECT_EQ(message(options).rfind("--coupling: must be in (-1, 1) (got 1)", 0), 0u);
  options = {};
  options.eigenvalue = -1.5;
  EXPECT_EQ(message(options).rfind("--eigenvalue: must be in (-1, 1) (got -1.5)", 0), 0u);
  options = {};
  options.repetitions = 0;
  EXPECT_EQ(message(options).rfind("--repetitions: must be >= 1", 0), 0u);
  EXPECT_THROW(ParseChainOrder("third"), std::invalid_argument);
  EXPECT_EQ(ParseChainOrder(ToString(ChainOrder::kSecond)), ChainOrder::kSecond);
}

}  // namespace
}  // namespace dlc
