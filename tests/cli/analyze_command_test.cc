// `dlc analyze`'s choice of lifted analysis and its predicted transient: the transient against
// the simulated study (a linear plant follows e^{j+1} = E e^j exactly), and the same figures in
// analysis.json whichever method computed them.

#include "cli/analyze_command.h"

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dlc/study/study.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

using test::FreshDir;

const std::string kScenarios = std::string(DLC_SOURCE_DIR) + "/scenarios/";

TEST(AnalyzeCommand, AutoIsDenseUpToTheThreshold) {
  EXPECT_EQ(ChooseLiftedMethod(AnalyzeMethod::kAuto, kDenseLiftedSizeMax / 2, 2),
            LiftedMethod::kDense);
  EXPECT_EQ(ChooseLiftedMethod(AnalyzeMethod::kAuto, kDenseLiftedSizeMax / 2 + 1, 2),
            LiftedMethod::kMatrixFree);
  EXPECT_EQ(ChooseLiftedMethod(AnalyzeMethod::kAuto, 100000, 32), LiftedMethod::kMatrixFree);
  EXPECT_EQ(ChooseLiftedMethod(AnalyzeMethod::kDense, 100000, 2), LiftedMethod::kDense);
  EXPECT_EQ(ChooseLiftedMethod(AnalyzeMethod::kMatrixFree, 1, 1), LiftedMethod::kMatrixFree);
}

// ‖e^j‖₂ of each repetition of the study itself, from the axes' reported rms errors.
std::vector<double> SimulatedErrorNorms(const Scenario& scenario) {
  const RunRecord record = RunInProcessStudy(scenario);
  std::vector<double> norms;
  for (const auto& reports : record.repetitions) {
    double squares = 0.0;
    for (const AxisRepetitionReport& report : reports) {
      squares += scenario.steps() * report.rms_error * report.rms_error;
    }
    norms.push_back(std::sqrt(squares));
  }
  return norms;
}

TEST(AnalyzeCommand, PredictedTransientIsTheSimulatedOneForALinearPlant) {
  for (const std::string coupling : {"0.5", "5"}) {
    Scenario loaded =
        LoadScenario(kScenarios + "example1.yaml", {"plant.coupling=" + coupling,
                                                    "repetitions=20"});
    const auto [scenario, plant, no_forecast] = PrepareStudy(loaded, RefuseUnstable::kNever);
    const std::vector<double> simulated = SimulatedErrorNorms(scenario);
    ASSERT_EQ(simulated.size(), 20u);
    for (LiftedMethod method : {LiftedMethod::kDense, LiftedMethod::kMatrixFree}) {
      const LiftedAnalysis analysis = AnalyzeScenario(scenario, *plant, method);
      const std::vector<double> predicted =
          PredictedTransient(scenario, *plant, analysis, method);
      ASSERT_EQ(predicted.size(), 20u);
      for (int j = 0; j < 20; ++j) {
        EXPECT_NEAR(predicted[j], simulated[j], 1e-9 * simulated[0])
            << "a = " << coupling << ", " << ToString(method) << ", repetition " << j + 1;
      }
    }
  }
}

TEST(AnalyzeCommand, FirstRepetitionErrorIsLiftedStepByStep) {
  const auto [scenario, plant, no_forecast] =
      PrepareStudy(LoadScenario(kScenarios + "three_axis_chain.yaml", {}), RefuseUnstable::kNever);
  const Eigen::VectorXd lifted = FirstRepetitionError(scenario);
  Scenario one = scenario;
  one.repetitions = 1;
  const RunRecord record = RunInProcessStudy(one);
  ASSERT_EQ(lifted.size(), 3 * scenario.steps());
  for (int i = 0; i < 3; ++i) {
    const AxisRepetitionReport& report = record.repetitions.at(0).at(i);
    for (int k = 0; k < scenario.steps(); ++k) {
      EXPECT_EQ(lifted(3 * k + i), report.desired(k + 1) - report.output(k + 1)) << i << " " << k;
    }
  }
}

nlohmann::json AnalysisJson(const std::string& scenario, const std::vector<std::string>& overrides,
                            const std::filesystem::path& out, AnalyzeMethod method) {
  RunAnalyze(kScenarios + scenario, overrides, out.string(), method);
  std::ifstream in(out / "analysis.json");
  return nlohmann::json::parse(in);
}

void ExpectSameFigures(const nlohmann::json& dense, const nlohmann::json& free) {
  EXPECT_EQ(dense.at("method"), "dense");
  EXPECT_EQ(free.at("method"), "matrix-free");
  const double sigma = dense.at("max_singular_value").get<double>();
  EXPECT_NEAR(free.at("max_singular_value").get<double>(), sigma, 1e-8 * sigma);
  EXPECT_EQ(dense.at("max_singular_value_bound").get<double>(), 0.0);
  EXPECT_LE(free.at("max_singular_value_bound").get<double>(), 1e-10);
  EXPECT_NEAR(free.at("spectral_radius").get<double>(), dense.at("spectral_radius").get<double>(),
              1e-9);
  EXPECT_EQ(free.at("coupled_condition_max"), dense.at("coupled_condition_max"));
  const auto& predicted_dense = dense.at("predicted_error_norm");
  const auto& predicted_free = free.at("predicted_error_norm");
  ASSERT_EQ(predicted_free.size(), predicted_dense.size());
  ASSERT_EQ(predicted_dense.size(), dense.at("repetitions").get<size_t>());
  for (size_t j = 0; j < predicted_dense.size(); ++j) {
    const double d = predicted_dense.at(j).get<double>();
    EXPECT_NEAR(predicted_free.at(j).get<double>(), d,
                1e-10 * predicted_dense.at(0).get<double>())
        << "repetition " << j + 1;
  }
  for (size_t i = 0; i < dense.at("axes").size(); ++i) {
    const double axis_sigma = dense.at("axes").at(i).at("max_singular_value").get<double>();
    EXPECT_NEAR(free.at("axes").at(i).at("max_singular_value").get<double>(), axis_sigma,
                1e-8 * axis_sigma);
    EXPECT_EQ(free.at("axes").at(i).at("gain"), dense.at("axes").at(i).at("gain"));
  }
}

TEST(AnalyzeCommand, BothMethodsWriteTheSameFigures) {
  const FreshDir dir("analyze_methods");
  const nlohmann::json dense =
      AnalysisJson("example1.yaml", {"plant.coupling=5"}, dir / "dense", AnalyzeMethod::kDense);
  const nlohmann::json free = AnalysisJson("example1.yaml", {"plant.coupling=5"}, dir / "free",
                                           AnalyzeMethod::kMatrixFree);
  ExpectSameFigures(dense, free);
  EXPECT_EQ(dense.at("predicted_error_norm").size(), 51u);  // one per repetition
  // ρ(E) = 0.66: after 50 repetitions the error is far below the first one.
  EXPECT_LT(dense.at("predicted_error_norm").at(50).get<double>(),
            1e-3 * dense.at("predicted_error_norm").at(0).get<double>());
}

TEST(AnalyzeCommand, BothMethodsWriteTheSameFiguresForTheRobot) {
  const FreshDir dir("analyze_methods_robot");
  const std::vector<std::string> overrides = {"sample_time=0.05"};
  ExpectSameFigures(AnalysisJson("example2.yaml", overrides, dir / "dense", AnalyzeMethod::kDense),
                    AnalysisJson("example2.yaml", overrides, dir / "free",
                                 AnalyzeMethod::kMatrixFree));
}

}  // namespace
}  // namespace dlc
