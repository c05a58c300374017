// `dlc analyze`'s choice of lifted analysis and its predicted transient: the transient against
// the simulated study (a linear plant follows e^{j+1} = E e^j exactly), the same figures in
// analysis.json whichever method computed them, and a MuJoCo plant with a joint no axis drives
// against its closed form.

#include "cli/analyze_command.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unsupported/Eigen/MatrixFunctions>

#include "dlc/analysis/matrix_free_lifted.h"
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

// --- a MuJoCo plant with more degrees of freedom than axes ---------------------------------
// The input coupling of a model whose third state belongs to no axis: input 0's largest
// entry elsewhere is 0.2 (axis 1's state; the 0.9 of no axis's is left out), input 1's is 0.5,
// each against its column's largest, 1. Without state_axis three states do not split over two
// axes; an axis beyond the model's is refused.
TEST(AnalyzeCommand, TheCouplingRatioCountsOnlyOtherAxesStates) {
  SampledLinearModel model;
  model.A = {Eigen::Matrix3d::Identity()};
  model.B = {(Eigen::MatrixXd(3, 2) << 1.0, 0.5, 0.2, 0.1, 0.9, 1.0).finished()};
  model.C = Eigen::MatrixXd::Zero(2, 3);
  model.C(0, 0) = model.C(1, 1) = 1.0;
  model.state_axis = {0, 1, -1};
  EXPECT_EQ(MaxCrossAxisCouplingRatio(model), 0.5);
  model.B[0](0, 1) = 0.1;  // now input 0's 0.2 is the largest
  EXPECT_EQ(MaxCrossAxisCouplingRatio(model), 0.2);
  model.state_axis.clear();
  EXPECT_THROW(MaxCrossAxisCouplingRatio(model), std::invalid_argument);
  model.state_axis = {0, 1, 2};
  EXPECT_THROW(MaxCrossAxisCouplingRatio(model), std::invalid_argument);
  model.state_axis = {0, 1};
  EXPECT_THROW(MaxCrossAxisCouplingRatio(model), std::invalid_argument);
}


// Three slides in series along x, the middle one passive (a spring of 40 N/m, a damper of
// 2 N s/m), no contacts (the spheres overlap), RK4 at 5 ms (it divides every T of the sweep;
// coarse, so that the test is quick): linear dynamics with a constant mass matrix, so the
// sampled model has a closed form (SlidesExactModel). The passive joint is the model's second
// degree of freedom, so the plant reorders the states ([x1, ẋ1, x3, ẋ3, x2, ẋ2]).
const char* const kSlides =
    "<mujoco><option timestep=\"0.005\" integrator=\"RK4\" gravity=\"0 0 0\">"
    "<flag contact=\"disable\"/></option><worldbody>"
    "<body name=\"base\"><joint name=\"x1\" type=\"slide\" axis=\"1 0 0\"/>"
    "<geom size=\"0.1\" mass=\"2\"/>"
    "<body name=\"spring\"><joint name=\"x2\" type=\"slide\" axis=\"1 0 0\" stiffness=\"40\""
    " damping=\"2\"/><geom size=\"0.1\" mass=\"0.5\"/>"
    "<body name=\"tip\"><joint name=\"x3\" type=\"slide\" axis=\"1 0 0\"/>"
    "<geom size=\"0.1\" mass=\"1\"/></body></body></body></worldbody></mujoco>";

// The scenario driving x1 and x3 of kSlides written into `dir` (the shipped MuJoCo robot's
// trajectories and learning).
std::vector<std::string> SlidesOverrides(const std::filesystem::path& dir) {
  std::ofstream(dir / "slides.xml") << kSlides;
  return {"plant.model=" + (dir / "slides.xml").string(), "plant.joints=[x1, x3]",
          "plant.kp=[100, 50]", "plant.kd=[20, 10]", "plant.units=[m, m]", "repetitions=20"};
}

// kSlides's sampled model at T = 0.1 s, p = 10, exactly: M q̈ = −K q − D q̇ + S u with the
// nested slides' mass matrix (body masses 2, 0.5, 1 kg: q1 moves all three, q2 the outer two,
// q3 the tip), K and D the servos' and the spring's, S putting u_0 on x1 and u_1 on x3; one
// matrix exponential of [A_c B_c; 0 0] T, its states reordered as the plant's.
SampledLinearModel SlidesExactModel() {
  const double base = 2.0, spring = 0.5, tip = 1.0, T = 0.1;
  Eigen::Matrix3d M;
  M << base + spring + tip, spring + tip, tip, spring + tip, spring + tip, tip, tip, tip, tip;
  const Eigen::Matrix3d K = Eigen::Vector3d(100.0, 40.0, 50.0).asDiagonal();
  const Eigen::Matrix3d D = Eigen::Vector3d(20.0, 2.0, 10.0).asDiagonal();
  Eigen::Matrix<double, 3, 2> S = Eigen::Matrix<double, 3, 2>::Zero();
  S(0, 0) = S(2, 1) = 1.0;
  Eigen::Matrix<double, 8, 8> augmented = Eigen::Matrix<double, 8, 8>::Zero();
  augmented.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity();
  augmented.block<3, 3>(3, 0) = -M.inverse() * K;
  augmented.block<3, 3>(3, 3) = -M.inverse() * D;
  augmented.block<3, 2>(3, 6) = M.inverse() * S;
  const Eigen::Matrix<double, 8, 8> exact = (augmented * T).exp();
  // The plant's state j is MuJoCo's tangent state order[j] ([q1 q2 q3 q̇1 q̇2 q̇3]).
  const int order[6] = {0, 3, 2, 5, 1, 4};
  Eigen::MatrixXd A(6, 6), B(6, 2);
  for (int row = 0; row < 6; ++row) {
    for (int col = 0; col < 6; ++col) A(row, col) = exact(order[row], order[col]);
    B.row(row) = exact.block<1, 2>(order[row], 6);
  }
  SampledLinearModel model;
  model.A.assign(10, A);
  model.B.assign(10, B);
  model.C = Eigen::MatrixXd::Zero(2, 6);
  model.C(0, 0) = model.C(1, 2) = 1.0;
  return model;
}

// The largest |B_ji| / max_j |B_ji| over inputs i and states j of axis `owner[j]` other than
// i (owner -1: no axis's), of one B.
double CrossAxisRatio(const Eigen::MatrixXd& B, const std::vector<int>& owner) {
  double largest = 0.0;
  for (int i = 0; i < B.cols(); ++i) {
    const double main = B.col(i).cwiseAbs().maxCoeff();
    for (int j = 0; j < B.rows(); ++j) {
      if (owner[j] >= 0 && owner[j] != i) largest = std::max(largest, std::abs(B(j, i)) / main);
    }
  }
  return largest;
}

// The analysis of a plant with a joint no axis drives (6 states for 2 axes, not 2 per axis)
// against the closed form: B(k), C_iB_i, the coupled and decoupled ρ and σ_max of the exact
// model's lifted system with the scenario's own learning, and the input coupling with the
// passive joint's states belonging to no axis. Read as 3 states per axis, the coupling would
// be another number (checked, so that the test would see that mistake). Measured: B(k) within
// 1.2e-6 of its largest entry (RK4 at 5 ms against the exact exponential), ρ, σ_max and the
// coupling within 1e-6 relative.
TEST(AnalyzeCommand, AMujocoJointNoAxisDrivesIsInTheAnalysis) {
  const FreshDir dir("analyze_passive_joint");
  const std::vector<std::string> overrides = SlidesOverrides(dir);
  const nlohmann::json analysis =
      AnalysisJson("mujoco_polar_robot.yaml", overrides, dir / "out", AnalyzeMethod::kDense);
  const SampledLinearModel exact = SlidesExactModel();
  ASSERT_EQ(analysis.at("steps"), 10);
  const auto& input_matrix = analysis.at("input_matrix");
  ASSERT_EQ(input_matrix.size(), 10u);
  for (int k = 0; k < 10; ++k) {
    ASSERT_EQ(input_matrix.at(k).size(), 6u);
    for (int j = 0; j < 6; ++j) {
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(input_matrix.at(k).at(j).at(i).get<double>(), exact.B[0](j, i),
                    1e-5 * exact.B[0].cwiseAbs().maxCoeff())
            << "B(" << k << ")[" << j << "," << i << "]";
      }
    }
  }
  const Eigen::MatrixXd influence = exact.C * exact.B[0];
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(analysis.at("input_influence").at(i).get<double>(), influence(i, i),
                1e-6 * influence(i, i));
  }

  const auto [scenario, plant, no_forecast] =
      PrepareStudy(LoadScenario(kScenarios + "mujoco_polar_robot.yaml", overrides),
                   RefuseUnstable::kNever);
  const LiftedAnalysis want = AnalyzeLifted(exact, [&] {
    std::vector<Eigen::MatrixXd> learning;
    for (const AxisLearningOperator& law : LearningOperators(scenario)) {
      Eigen::MatrixXd L(10, 10);
      for (int col = 0; col < 10; ++col) L.col(col) = law.times(Eigen::VectorXd::Unit(10, col));
      learning.push_back(L);
    }
    return learning;
  }());
  auto expect_close = [](const nlohmann::json& got, double want, const std::string& what) {
    EXPECT_NEAR(got.get<double>(), want, 1e-6 * want) << what;
  };
  expect_close(analysis.at("spectral_radius"), want.spectral_radius, "spectral radius");
  expect_close(analysis.at("max_singular_value"), want.max_singular_value, "max singular value");
  for (int i = 0; i < 2; ++i) {
    const nlohmann::json& axis = analysis.at("axes").at(i);
    expect_close(axis.at("spectral_radius"), want.axes[i].spectral_radius, "axis spectral radius");
    expect_close(axis.at("max_singular_value"), want.axes[i].max_singular_value,
                 "axis max singular value");
  }

  const double coupling = CrossAxisRatio(exact.B[0], {0, 0, 1, 1, -1, -1});
  std::cout << "max coupling ratio " << analysis.at("max_coupling_ratio") << ", closed form "
            << coupling << "; read as 3 states per axis "
            << CrossAxisRatio(exact.B[0], {0, 0, 0, 1, 1, 1}) << "\n";
  expect_close(analysis.at("max_coupling_ratio"), coupling, "max coupling ratio");
  EXPECT_GT(std::abs(CrossAxisRatio(exact.B[0], {0, 0, 0, 1, 1, 1}) - coupling), 0.01);
  // The sweep's row at the scenario's own T is the analysis itself.
  const nlohmann::json& first_row = analysis.at("sample_time_sweep").at(0);
  EXPECT_EQ(first_row.at("sample_time"), 0.1);
  EXPECT_EQ(first_row.at("spectral_radius"), analysis.at("spectral_radius"));
  EXPECT_EQ(first_row.at("max_coupling_ratio"), analysis.at("max_coupling_ratio"));
}

TEST(AnalyzeCommand, BothMethodsWriteTheSameFiguresForAMujocoPlant) {
  const FreshDir dir("analyze_methods_mujoco");
  const std::vector<std::string> overrides = SlidesOverrides(dir);
  ExpectSameFigures(
      AnalysisJson("mujoco_polar_robot.yaml", overrides, dir / "dense", AnalyzeMethod::kDense),
      AnalysisJson("mujoco_polar_robot.yaml", overrides, dir / "free",
                   AnalyzeMethod::kMatrixFree));
}

// The shipped six-joint arm, nonlinear and coupled through its mass matrix: both lifted
// analyses and both predicted transients agree (the analysis without its sample-time sweep).
TEST(AnalyzeCommand, BothMethodsAgreeForTheSixJointArm) {
  const auto [scenario, plant, no_forecast] = PrepareStudy(
      LoadScenario(kScenarios + "mujoco_ur5e_class_arm.yaml", {"repetitions=10"}),
      RefuseUnstable::kNever);
  const SampledLinearModel model = plant->Linearize(scenario.learning.output);
  const LiftedAnalysis dense = AnalyzeScenario(scenario, model, LiftedMethod::kDense);
  const LiftedAnalysis free = AnalyzeScenario(scenario, model, LiftedMethod::kMatrixFree);
  EXPECT_NEAR(free.spectral_radius, dense.spectral_radius, 1e-9);
  EXPECT_NEAR(free.max_singular_value, dense.max_singular_value, 1e-8 * dense.max_singular_value);
  for (size_t i = 0; i < dense.axes.size(); ++i) {
    EXPECT_NEAR(free.axes[i].max_singular_value, dense.axes[i].max_singular_value,
                1e-8 * dense.axes[i].max_singular_value)
        << "axis " << i;
  }
  const std::vector<double> predicted_dense =
      PredictedTransient(scenario, model, dense, LiftedMethod::kDense);
  const std::vector<double> predicted_free =
      PredictedTransient(scenario, model, free, LiftedMethod::kMatrixFree);
  ASSERT_EQ(predicted_dense.size(), 10u);
  for (size_t j = 0; j < predicted_dense.size(); ++j) {
    EXPECT_NEAR(predicted_free[j], predicted_dense[j], 1e-10 * predicted_dense[0]) << j + 1;
  }
}

// The predicted transient against the simulated study: the linear kSlides to the finite
// differences' accuracy; the nonlinear two-link arm within what its nonlinearity leaves
// (measured: 1.1e-3 of ‖e¹‖; the prediction is of the linearization about the reference).
TEST(AnalyzeCommand, PredictedTransientOfAMujocoPlantIsTheSimulatedOne) {
  const FreshDir dir("predicted_mujoco");
  struct Case {
    std::string scenario;
    std::vector<std::string> overrides;
    double tolerance;  // relative to ‖e¹‖
  };
  for (const Case& c : {Case{"mujoco_polar_robot.yaml", SlidesOverrides(dir), 1e-6},
                        Case{"mujoco_two_link_arm.yaml", {"repetitions=20"}, 0.01}}) {
    const auto [scenario, plant, no_forecast] =
        PrepareStudy(LoadScenario(kScenarios + c.scenario, c.overrides), RefuseUnstable::kNever);
    const std::vector<double> simulated = SimulatedErrorNorms(scenario);
    const LiftedAnalysis analysis = AnalyzeScenario(scenario, *plant, LiftedMethod::kDense);
    const std::vector<double> predicted =
        PredictedTransient(scenario, *plant, analysis, LiftedMethod::kDense);
    ASSERT_EQ(predicted.size(), simulated.size());
    double worst = 0.0;
    for (size_t j = 0; j < simulated.size(); ++j) {
      worst = std::max(worst, std::abs(predicted[j] - simulated[j]) / simulated[0]);
    }
    std::cout << c.scenario << ": max_j |predicted - simulated| / |e^1| = " << worst
              << " (|e^1| " << simulated[0] << ", |e^20| " << simulated.back() << ")\n";
    EXPECT_LT(worst, c.tolerance) << c.scenario;
    // And learning did something the prediction had to follow.
    EXPECT_LT(simulated.back(), 0.1 * simulated[0]) << c.scenario;
  }
}

}  // namespace
}  // namespace dlc
