#include "dlc/analysis/lifted_analysis.h"

#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/random_models.h"

namespace dlc {
namespace {

constexpr int kSteps = 50;
const Eigen::Vector2d kOutputGains(0.099, 0.077);

// Example 1 (paper eq. 30), built here by hand: A = [[0.905, a], [0, 0.923]], B = I,
// C = diag(0.099, 0.077), p = 50.
SampledLinearModel Example1(double coupling) {
  Eigen::Matrix2d A;
  A << 0.905, coupling,
       0.0, 0.923;
  SampledLinearModel model;
  model.A.assign(kSteps, A);
  model.B.assign(kSteps, Eigen::Matrix2d::Identity());
  model.C = kOutputGains.asDiagonal();
  return model;
}

// Toeplitz L with first column φ, −φ, φ, … (written out, independent of the learning-law code).
Eigen::MatrixXd Alternating(double gain, int p) {
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(p, p);
  for (int k = 0; k < p; ++k) {
    for (int l = 0; l <= k; ++l) L(k, l) = ((k - l) % 2 == 0) ? gain : -gain;
  }
  return L;
}

std::vector<Eigen::MatrixXd> Example1Learning() {
  return {Alternating(0.34 / kOutputGains(0), kSteps), Alternating(0.34 / kOutputGains(1), kSteps)};
}

// Simulates x(k+1) = A(k) x(k) + B(k) u(k), y = C x, x(0) = 0, and returns y(1..p) stacked step by
// step; u is stacked the same way (u(0..p-1)).
Eigen::VectorXd Simulate(const SampledLinearModel& model, const Eigen::VectorXd& u) {
  const int m = model.num_axes();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(model.num_states());
  Eigen::VectorXd y(model.steps() * m);
  for (int k = 0; k < model.steps(); ++k) {
    x = model.A[k] * x + model.B[k] * u.segment(k * m, m);
    y.segment(k * m, m) = model.C * x;
  }
  return y;
}

// The largest singular value by a second method: sqrt of the largest eigenvalue of EᵀE.
double MaxSingularValueByGram(const Eigen::MatrixXd& E) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(E.transpose() * E);
  return std::sqrt(solver.eigenvalues().maxCoeff());
}

class Example1Coupling : public ::testing::TestWithParam<double> {};

TEST_P(Example1Coupling, ConvergenceRateIsTheDesignEigenvalue) {
  const LiftedAnalysis analysis = AnalyzeLifted(Example1(GetParam()), Example1Learning());
  // The closed form: every diagonal block of E is diag(1 − c_i φ_i) = diag(0.66, 0.66).
  EXPECT_NEAR(analysis.spectral_radius, 0.66, 1e-9);
  EXPECT_NEAR(analysis.coupled_condition_max, 0.66, 1e-12);
  EXPECT_NEAR(analysis.decoupled_condition_max, 0.66, 1e-12);
  ASSERT_EQ(analysis.coupled_condition.size(), kSteps);
  EXPECT_LT((analysis.coupled_condition.array() - 0.66).abs().maxCoeff(), 1e-12);
  ASSERT_EQ(analysis.axes.size(), 2u);
  for (const AxisAnalysis& axis : analysis.axes) {
    ASSERT_EQ(axis.condition.size(), kSteps);
    EXPECT_LT((axis.condition.array() - 0.66).abs().maxCoeff(), 1e-12);
    EXPECT_NEAR(axis.spectral_radius, 0.66, 1e-9);
    EXPECT_NEAR(axis.max_singular_value, MaxSingularValueByGram(axis.E), 1e-9);
  }
  EXPECT_NEAR(analysis.max_singular_value, MaxSingularValueByGram(analysis.E), 1e-9);
}

TEST_P(Example1Coupling, LiftedPlantEqualsSimulatedImpulseResponses) {
  const SampledLinearModel model = Example1(GetParam());
  const Eigen::MatrixXd P = LiftedPlant(model);
  ASSERT_EQ(P.rows(), 2 * kSteps);
  ASSERT_EQ(P.cols(), 2 * kSteps);
  for (int column = 0; column < 2 * kSteps; ++column) {
    const Eigen::VectorXd pulse = Eigen::VectorXd::Unit(2 * kSteps, column);
    const Eigen::VectorXd response = Simulate(model, pulse);
    EXPECT_LT((P.col(column) - response).cwiseAbs().maxCoeff(),
              1e-12 * std::max(1.0, response.cwiseAbs().maxCoeff()))
        << "column " << column;
  }
}

TEST_P(Example1Coupling, DecoupledPlantIsTheScalarSubsystem) {
  // A is upper triangular, so each axis alone sees y_i(k+1) = c_i Σ a_ii^(k−l) u_i(l).
  const Eigen::MatrixXd P = LiftedPlant(Example1(GetParam()));
  const double diagonal[2] = {0.905, 0.923};
  for (int i = 0; i < 2; ++i) {
    const Eigen::MatrixXd Pi = DecoupledLiftedPlant(P, 2, i);
    ASSERT_EQ(Pi.rows(), kSteps);
    for (int k = 0; k < kSteps; ++k) {
      for (int l = 0; l < kSteps; ++l) {
        const double expected = l <= k ? kOutputGains(i) * std::pow(diagonal[i], k - l) : 0.0;
        ASSERT_NEAR(Pi(k, l), expected, 1e-14) << "axis " << i << " (" << k << ", " << l << ")";
      }
    }
  }
}

TEST_P(Example1Coupling, ErrorEvolutionMatchesLiftedPrediction) {
  const SampledLinearModel model = Example1(GetParam());
  const LiftedAnalysis analysis = AnalyzeLifted(model, Example1Learning());
  const double gains[2] = {0.34 / kOutputGains(0), 0.34 / kOutputGains(1)};

  // Desired outputs y*(1..p): smooth, non-trivial and different per axis.
  Eigen::VectorXd desired(2 * kSteps);
  for (int k = 0; k < kSteps; ++k) {
    const double t = (k + 1) * 0.02;
    desired(2 * k) = 0.5 * std::sin(M_PI * t) * std::sin(M_PI * t);
    desired(2 * k + 1) = t * t * (3.0 - 2.0 * t);
  }
  // A plain ILC loop: u(k) ← u(k) + δu(k), δu(k) = φ e(k+1) − δu(k−1), per axis.
  Eigen::VectorXd u = desired;  // initial input "desired": u^1(k) = y*(k+1)
  Eigen::VectorXd previous_error = desired - Simulate(model, u);
  for (int repetition = 2; repetition <= 8; ++repetition) {
    for (int i = 0; i < 2; ++i) {
      double correction = 0.0;
      for (int k = 0; k < kSteps; ++k) {
        correction = gains[i] * previous_error(2 * k + i) - correction;
        u(2 * k + i) += correction;
      }
    }
    const Eigen::VectorXd error = desired - Simulate(model, u);
    const Eigen::VectorXd predicted = analysis.E * previous_error;
    const double scale = std::max(1.0, error.cwiseAbs().maxCoeff());
    EXPECT_LT((error - predicted).cwiseAbs().maxCoeff(), 1e-12 * scale)
        << "repetition " << repetition;
    previous_error = error;
  }
}

INSTANTIATE_TEST_SUITE_P(Couplings, Example1Coupling, ::testing::Values(0.0, 0.5, 5.0));

TEST(LiftedAnalysis, SingularValueAboveOneWhileSpectralRadiusBelowOne) {
  // With strong coupling the error converges (ρ < 1) but its norm need not fall monotonically.
  const LiftedAnalysis analysis = AnalyzeLifted(Example1(5.0), Example1Learning());
  const double by_gram = MaxSingularValueByGram(analysis.E);
  EXPECT_LT(analysis.spectral_radius, 1.0);
  EXPECT_GT(by_gram, 1.0);
  EXPECT_NEAR(analysis.max_singular_value, by_gram, 1e-9 * by_gram);
  // An error along the top right singular vector grows in the next repetition.
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(analysis.E, Eigen::ComputeFullV);
  const Eigen::VectorXd worst = svd.matrixV().col(0);
  EXPECT_GT((analysis.E * worst).norm(), 1.0);
}

TEST(LiftedAnalysis, TimeVaryingPlantMatchesSimulation) {
  const SampledLinearModel model = test::RandomTimeVaryingModel(6, 3, 2, 42);
  const Eigen::MatrixXd P = LiftedPlant(model);
  for (int column = 0; column < P.cols(); ++column) {
    const Eigen::VectorXd response = Simulate(model, Eigen::VectorXd::Unit(P.cols(), column));
    EXPECT_LT((P.col(column) - response).cwiseAbs().maxCoeff(), 1e-12) << "column " << column;
  }
  // Causality: nothing above the block diagonal.
  for (int k = 0; k < 6; ++k) {
    EXPECT_TRUE(P.block(2 * k, 2 * k + 2, 2, P.cols() - 2 * k - 2).isZero(0.0));
  }
}

TEST(LiftedAnalysis, SpectralRadiusAgreesWithGeneralEigensolverWhenWellConditioned) {
  // Few steps and random time-varying blocks: distinct eigenvalues, so a general eigensolver on
  // the whole E is accurate and serves as the reference.
  const SampledLinearModel model = test::RandomTimeVaryingModel(4, 3, 2, 7);
  std::mt19937 engine(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<Eigen::MatrixXd> learning(2, Eigen::MatrixXd::Zero(4, 4));
  for (auto& L : learning)
    for (int k = 0; k < 4; ++k)
      for (int l = 0; l <= k; ++l) L(k, l) = uniform(engine);
  const LiftedAnalysis analysis = AnalyzeLifted(model, learning);
  const Eigen::MatrixXd E =
      Eigen::MatrixXd::Identity(8, 8) - LiftedPlant(model) * LiftedLearning(learning);
  EXPECT_TRUE(analysis.E.isApprox(E, 1e-14));
  EXPECT_NEAR(analysis.spectral_radius, E.eigenvalues().cwiseAbs().maxCoeff(), 1e-9);
  // Condition (21) per step is the spectral radius of E's diagonal block there.
  for (int k = 0; k < 4; ++k) {
    const double block_radius = E.block(2 * k, 2 * k, 2, 2).eigenvalues().cwiseAbs().maxCoeff();
    EXPECT_NEAR(analysis.coupled_condition(k), block_radius, 1e-12) << "step " << k;
  }
  EXPECT_NEAR(analysis.coupled_condition_max, analysis.spectral_radius, 1e-12);
  EXPECT_NEAR(analysis.max_singular_value, MaxSingularValueByGram(E), 1e-9);
}

TEST(LiftedAnalysis, CoupledConditionSeesInputCoupling) {
  // B(k) with off-diagonal terms: the decoupled condition ignores them, the coupled one does not.
  SampledLinearModel model;
  Eigen::Matrix2d B;
  B << 1.0, 0.3,
       0.4, 1.0;
  model.A.assign(3, Eigen::Matrix2d::Identity() * 0.5);
  model.B.assign(3, B);
  model.C = Eigen::Matrix2d::Identity();
  const std::vector<Eigen::MatrixXd> learning(2, 0.5 * Eigen::MatrixXd::Identity(3, 3));
  const LiftedAnalysis analysis = AnalyzeLifted(model, learning);
  EXPECT_NEAR(analysis.decoupled_condition_max, 0.5, 1e-15);
  // I − 0.5 B has eigenvalues 0.5 ± 0.5 sqrt(0.12).
  EXPECT_NEAR(analysis.coupled_condition_max, 0.5 + 0.5 * std::sqrt(0.12), 1e-14);
  EXPECT_NEAR(analysis.spectral_radius, 0.5 + 0.5 * std::sqrt(0.12), 1e-12);
}

TEST(LiftedAnalysis, LiftedLearningInterleavesAxes) {
  const Eigen::MatrixXd L0 = (Eigen::MatrixXd(2, 2) << 1, 0, 2, 3).finished();
  const Eigen::MatrixXd L1 = (Eigen::MatrixXd(2, 2) << 4, 0, 5, 6).finished();
  const Eigen::MatrixXd L = LiftedLearning({L0, L1});
  Eigen::MatrixXd expected(4, 4);
  expected << 1, 0, 0, 0,
              0, 4, 0, 0,
              2, 0, 3, 0,
              0, 5, 0, 6;
  EXPECT_EQ(L, expected);
  EXPECT_THROW(LiftedLearning({L0, Eigen::MatrixXd::Identity(3, 3)}), std::invalid_argument);
}

TEST(LiftedAnalysis, RejectsMismatchedInputs) {
  const SampledLinearModel model = Example1(0.5);
  EXPECT_THROW(AnalyzeLifted(model, {Alternating(1.0, kSteps)}), std::invalid_argument);
  EXPECT_THROW(AnalyzeLifted(model, {Alternating(1.0, 10), Alternating(1.0, 10)}),
               std::invalid_argument);
  SampledLinearModel broken = model;
  broken.B[3] = Eigen::MatrixXd::Identity(3, 2);
  EXPECT_THROW(LiftedPlant(broken), std::invalid_argument);
  EXPECT_THROW(DecoupledLiftedPlant(LiftedPlant(model), 2, 2), std::invalid_argument);
}

TEST(CouplingRatios, EachColumnAgainstItsLargestEntry) {
  SampledLinearModel model;
  Eigen::MatrixXd B0(3, 2), B1(3, 2);
  B0 << 0.1, 0.0,
        2.0, -0.5,
        -0.4, 4.0;
  B1 = 0.5 * B0;
  B1(0, 0) = 0.0;
  model.A.assign(2, Eigen::Matrix3d::Identity());
  model.B = {B0, B1};
  model.C = Eigen::MatrixXd::Identity(2, 3);
  const Eigen::MatrixXd ratios = CouplingRatios(model);
  ASSERT_EQ(ratios.rows(), 2);
  ASSERT_EQ(ratios.cols(), 6);
  // Columns j·m + i: state j, input i.
  const double expected0[6] = {0.05, 0.0, 1.0, 0.125, 0.2, 1.0};
  const double expected1[6] = {0.0, 0.0, 1.0, 0.125, 0.2, 1.0};
  for (int c = 0; c < 6; ++c) {
    EXPECT_NEAR(ratios(0, c), expected0[c], 1e-15) << c;
    EXPECT_NEAR(ratios(1, c), expected1[c], 1e-15) << c;
  }
}

TEST(StepEigenvalues, KnownSpectra) {
  const double r = 0.9, angle = 0.3;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Zero();
  rotation.topLeftCorner<2, 2>() << r * std::cos(angle), -r * std::sin(angle),
                                    r * std::sin(angle), r * std::cos(angle);
  rotation(2, 2) = 0.95;
  SampledLinearModel model;
  model.A = {rotation, Eigen::Vector3d(0.2, -0.7, 0.5).asDiagonal().toDenseMatrix()};
  model.B.assign(2, Eigen::MatrixXd::Zero(3, 1));
  model.C = Eigen::MatrixXd::Zero(1, 3);
  const Eigen::MatrixXcd values = StepEigenvalues(model);
  ASSERT_EQ(values.rows(), 2);
  ASSERT_EQ(values.cols(), 3);
  const std::complex<double> expected0[3] = {0.95, std::polar(r, angle), std::polar(r, -angle)};
  const std::complex<double> expected1[3] = {-0.7, 0.5, 0.2};
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(std::abs(values(0, c) - expected0[c]), 1e-12) << c;
    EXPECT_LT(std::abs(values(1, c) - expected1[c]), 1e-12) << c;
  }
}

}  // namespace
}  // namespace dlc
