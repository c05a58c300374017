// The laws pd, lead and norm_optimal against matrices built by hand and an independent solve,
// their products against their matrices, and the per-axis rule (axes.N.rule).
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dlc/learning/learning_law.h"
#include "tests/support/random_vector.h"

namespace dlc {
namespace {

using ::testing::HasSubstr;
using test::RandomUniformVector;

// The law's products against its matrix, and the matrix against `expected`.
void ExpectProductsOf(const LearningLaw& law, const Eigen::MatrixXd& expected) {
  EXPECT_EQ(law.matrix(), expected);
  EXPECT_EQ(law.diagonal(), Eigen::VectorXd(expected.diagonal()));
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const Eigen::VectorXd x = RandomUniformVector(law.steps(), seed);
    EXPECT_LT((law.Correction(x) - expected * x).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((law.TransposedCorrection(x) - expected.transpose() * x).cwiseAbs().maxCoeff(),
              1e-14);
  }
}

TEST(PdLaw, IsTheBidiagonalMatrixOfItsDefinition) {
  const double gp = 2.5, gd = 0.75;
  const int p = 12;
  // δu(k) = γp e(k+1) + γd (e(k+1) − e(k)), e(0) = 0; entry k of an error vector is e(k+1).
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(p, p);
  for (int k = 0; k < p; ++k) {
    L(k, k) = gp + gd;
    if (k > 0) L(k, k - 1) = -gd;
  }
  const LearningLaw law = LearningLaw::ProportionalDerivative(gp, gd, p);
  ExpectProductsOf(law, L);
  EXPECT_TRUE(law.causal());
  // Written out as the definition reads, the first sample's e(0) = 0.
  const Eigen::VectorXd e = RandomUniformVector(p, 9);
  const Eigen::VectorXd du = law.Correction(e);
  EXPECT_NEAR(du(0), gp * e(0) + gd * e(0), 1e-15);
  for (int k = 1; k < p; ++k) EXPECT_NEAR(du(k), gp * e(k) + gd * (e(k) - e(k - 1)), 1e-14);
}

TEST(LeadLaw, IsTheShiftedDiagonalWithErrorsBeyondPTakenAsZero) {
  const double gain = 1.5;
  const int p = 10;
  for (int lead : {0, 1, 3, 9}) {
    Eigen::MatrixXd L = Eigen::MatrixXd::Zero(p, p);
    for (int k = 0; k + lead < p; ++k) L(k, k + lead) = gain;  // δu(k) = γ e(k+1+lead)
    const LearningLaw law = LearningLaw::PhaseLead(gain, lead, p);
    ExpectProductsOf(law, L);
    EXPECT_EQ(law.causal(), lead == 0);
    // The last `lead` inputs are not corrected.
    const Eigen::VectorXd du = law.Correction(Eigen::VectorXd::Ones(p));
    EXPECT_EQ(du.tail(lead), Eigen::VectorXd::Zero(lead));
  }
  EXPECT_THROW(LearningLaw::PhaseLead(gain, p, p), std::invalid_argument);
  EXPECT_THROW(LearningLaw::PhaseLead(gain, -1, p), std::invalid_argument);
}

// A lower-triangular Toeplitz P from Markov parameters h_k = c a^k b.
Eigen::MatrixXd FirstOrderLiftedPlant(double a, double cb, int p) {
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(p, p);
  for (int k = 0; k < p; ++k) {
    for (int l = 0; l <= k; ++l) P(k, l) = cb * std::pow(a, k - l);
  }
  return P;
}

TEST(NormOptimalLaw, EqualsAnIndependentSolveOfItsNormalEquations) {
  const int p = 40;
  const Eigen::MatrixXd P = FirstOrderLiftedPlant(0.9, 0.1, p);
  const double q = 3.0, r = 0.02;
  const LearningLaw law = LearningLaw::NormOptimal(P, q, r);
  EXPECT_FALSE(law.causal());
  // Independent: the minimizer of q‖e − P δu‖² + r‖δu‖² is the least-squares solution of the
  // stacked system [√q P; √r I] δu = [√q e; 0], by Householder QR, column by column of e.
  Eigen::MatrixXd stacked(2 * p, p);
  stacked << std::sqrt(q) * P, std::sqrt(r) * Eigen::MatrixXd::Identity(p, p);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(2 * p, p);
  rhs.topRows(p) = std::sqrt(q) * Eigen::MatrixXd::Identity(p, p);
  const Eigen::MatrixXd independent = stacked.colPivHouseholderQr().solve(rhs);
  EXPECT_LT((law.matrix() - independent).cwiseAbs().maxCoeff(), 1e-9 * independent.norm());
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const Eigen::VectorXd x = RandomUniformVector(p, seed);
    EXPECT_LT((law.Correction(x) - independent * x).norm(), 1e-9 * x.norm() * independent.norm());
    EXPECT_LT((law.TransposedCorrection(x) - independent.transpose() * x).norm(),
              1e-9 * x.norm() * independent.norm());
  }
  // Its E = I − P L = r (q P Pᵀ + r I)⁻¹ (push-through): symmetric, eigenvalues in (0, 1).
  const Eigen::MatrixXd E = Eigen::MatrixXd::Identity(p, p) - P * law.matrix();
  const Eigen::MatrixXd closed =
      r * (q * P * P.transpose() + r * Eigen::MatrixXd::Identity(p, p)).inverse();
  EXPECT_LT((E - closed).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(NormOptimalLaw, RefusesBadWeightsAndTooManySteps) {
  const Eigen::MatrixXd P = FirstOrderLiftedPlant(0.5, 1.0, 5);
  EXPECT_THROW(LearningLaw::NormOptimal(P, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(LearningLaw::NormOptimal(P, 1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(LearningLaw::NormOptimal(Eigen::MatrixXd::Ones(3, 4), 1.0, 1.0),
               std::invalid_argument);
  const std::string problem = NormOptimalSizeProblem(kNormOptimalStepsMax + 1);
  EXPECT_THAT(problem, HasSubstr("p = 2001 would need 64.06 MB"));
  EXPECT_THAT(problem, HasSubstr("limited to p <= 2000"));
  EXPECT_EQ(problem.find('\n'), std::string::npos);
}

Scenario TwoAxes() {
  Scenario scenario;
  scenario.sample_time = 0.1;
  scenario.duration = 1.0;  // p = 10
  scenario.learning.rule = LearningRule::kIntegral;
  scenario.axes.resize(2);
  scenario.axes[0].input_influence = 0.5;
  scenario.axes[1].input_influence = 0.25;
  return scenario;
}

TEST(AxisRule, OverridesLearningRuleForItsAxisOnly) {
  Scenario scenario = TwoAxes();
  scenario.axes[1].rule = LearningRule::kPd;
  scenario.axes[1].derivative_gain = 0.5;
  // Axis 0 keeps learning.rule's integral law, (1 − 0.66)/0.5 on the diagonal.
  EXPECT_EQ(MakeLearningLaw(scenario, 0).matrix(),
            Eigen::MatrixXd(((1.0 - 0.66) / 0.5) * Eigen::MatrixXd::Identity(10, 10)));
  // Axis 1: γp = (1 − λ)/C_1B_1 and γd = 0.5.
  const double gp = (1.0 - 0.66) / 0.25;
  EXPECT_EQ(MakeLearningLaw(scenario, 1).matrix(),
            LearningLaw::ProportionalDerivative(gp, 0.5, 10).matrix());
  scenario.axes[1].rule = LearningRule::kLead;
  scenario.axes[1].derivative_gain.reset();
  scenario.axes[1].lead = 2;
  scenario.axes[1].gain = 1.25;
  EXPECT_EQ(MakeLearningLaw(scenario, 1).matrix(),
            LearningLaw::PhaseLead(1.25, 2, 10).matrix());
}

TEST(AxisRule, NormOptimalTakesItsPlantFromItsAxis) {
  Scenario scenario = TwoAxes();
  scenario.axes[0].rule = LearningRule::kNormOptimal;
  scenario.axes[0].weight_r = 0.5;
  try {
    MakeLearningLaw(scenario, 0);
    ADD_FAILURE() << "no P_0 accepted";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("axes.0.impulse_response: rule norm_optimal needs"));
  }
  const Eigen::MatrixXd P = FirstOrderLiftedPlant(0.8, 0.5, 10);
  scenario.axes[0].impulse_response = Eigen::VectorXd(P.col(0));
  const Eigen::MatrixXd from_column = MakeLearningLaw(scenario, 0).matrix();
  EXPECT_EQ(from_column, LearningLaw::NormOptimal(P, 1.0, 0.5).matrix());
  scenario.axes[0].impulse_response.reset();
  scenario.axes[0].lifted_plant = P;
  EXPECT_EQ(MakeLearningLaw(scenario, 0).matrix(), from_column);
  scenario.axes[0].lifted_plant = Eigen::MatrixXd::Identity(9, 9);
  try {
    MakeLearningLaw(scenario, 0);
    ADD_FAILURE() << "a 9x9 P_0 accepted at p = 10";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("axes.0.lifted_plant: expected 10x10"));
  }
}

}  // namespace
}  // namespace dlc
