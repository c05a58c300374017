#include "dlc/learning/learning_law.h"

#include <chrono>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/random_vector.h"

namespace dlc {
namespace {

using ::testing::HasSubstr;
using test::RandomUniformVector;

// The paper's eq. (2) with alternating signs, written out entry by entry.
Eigen::MatrixXd AlternatingMatrixByHand(double gain, int p) {
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(p, p);
  for (int k = 0; k < p; ++k) {
    for (int l = 0; l <= k; ++l) L(k, l) = ((k - l) % 2 == 0 ? gain : -gain);
  }
  return L;
}

// The header's alternating sum δu(k) = φ Σ_{m=0..k} (−1)^m e(k+1−m), evaluated directly.
Eigen::VectorXd AlternatingSum(double gain, const Eigen::VectorXd& e) {
  Eigen::VectorXd du = Eigen::VectorXd::Zero(e.size());
  for (int k = 0; k < e.size(); ++k) {
    for (int m = 0; m <= k; ++m) du(k) += gain * (m % 2 == 0 ? 1.0 : -1.0) * e(k - m);
  }
  return du;
}

TEST(LearningLaw, AlternatingMatrixIsToeplitzWithAlternatingColumn) {
  const double gain = 0.34 / 0.099;
  const LearningLaw law = LearningLaw::Alternating(gain, 50);
  EXPECT_EQ(law.steps(), 50);
  EXPECT_TRUE(law.matrix().isApprox(AlternatingMatrixByHand(gain, 50), 0.0));
}

TEST(LearningLaw, AlternatingRecursionEqualsMatrixProduct) {
  const double gain = 0.34 / 0.077;
  const LearningLaw law = LearningLaw::Alternating(gain, 50);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Eigen::VectorXd e = RandomUniformVector(50, seed);
    const Eigen::VectorXd recursive = law.Correction(e);
    EXPECT_LT((recursive - law.matrix() * e).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((recursive - AlternatingSum(gain, e)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(LearningLaw, FromColumnReproducesAlternating) {
  const double gain = 2.5;
  const int p = 17;
  Eigen::VectorXd column(p);
  for (int m = 0; m < p; ++m) column(m) = (m % 2 == 0 ? gain : -gain);
  const LearningLaw toeplitz = LearningLaw::FromColumn(column);
  const LearningLaw alternating = LearningLaw::Alternating(gain, p);
  EXPECT_EQ(toeplitz.matrix(), alternating.matrix());
  const Eigen::VectorXd e = RandomUniformVector(p, 7);
  EXPECT_LT((toeplitz.Correction(e) - alternating.Correction(e)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(LearningLaw, FromColumnBuildsGeneralToeplitz) {
  const Eigen::Vector3d column(1.0, 2.0, 3.0);
  Eigen::Matrix3d expected;
  expected << 1, 0, 0,
              2, 1, 0,
              3, 2, 1;
  const LearningLaw law = LearningLaw::FromColumn(column);
  EXPECT_EQ(law.matrix(), Eigen::MatrixXd(expected));
  const Eigen::Vector3d e(1.0, -1.0, 0.5);
  EXPECT_TRUE(law.Correction(e).isApprox(Eigen::Vector3d(1.0, 1.0, 1.5), 1e-15));
}

TEST(LearningLaw, IntegralIsGainTimesError) {
  const LearningLaw law = LearningLaw::Integral(3.0, 10);
  const Eigen::VectorXd e = RandomUniformVector(10, 3);
  EXPECT_TRUE(law.matrix().isApprox(3.0 * Eigen::MatrixXd::Identity(10, 10), 0.0));
  EXPECT_LT((law.Correction(e) - 3.0 * e).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(LearningLaw, AlternatingEigenvalueDiagonal) {
  const double lambda = 0.66, influence = 0.099;
  const int p = 9;
  const LearningLaw law = LearningLaw::AlternatingEigenvalue(lambda, influence, p);
  const Eigen::MatrixXd& L = law.matrix();
  EXPECT_TRUE(Eigen::MatrixXd(L.triangularView<Eigen::StrictlyLower>()).isZero(0.0));
  EXPECT_TRUE(Eigen::MatrixXd(L.triangularView<Eigen::StrictlyUpper>()).isZero(0.0));
  for (int k = 0; k < p; ++k) {
    const double expected = (k % 2 == 0 ? 1.0 - lambda : 1.0 + lambda) / influence;
    EXPECT_NEAR(L(k, k), expected, 1e-13) << "k = " << k;
    // The defining property: the learning eigenvalue 1 − C_iB_i φ_k alternates ±λ.
    EXPECT_NEAR(1.0 - influence * L(k, k), k % 2 == 0 ? lambda : -lambda, 1e-13);
  }
  const Eigen::VectorXd e = RandomUniformVector(p, 11);
  EXPECT_LT((law.Correction(e) - L * e).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(LearningLaw, FromMatrixUsesTheWholeLowerTriangle) {
  Eigen::MatrixXd L(3, 3);
  L << 1.0, 0.0, 0.0,
       0.5, 2.0, 0.0,
      -1.0, 0.25, 3.0;
  const LearningLaw law = LearningLaw::FromMatrix(L);
  const Eigen::Vector3d e(2.0, -4.0, 8.0);
  // Hand-computed: [2, 1 − 8, −2 − 1 + 24].
  EXPECT_TRUE(law.Correction(e).isApprox(Eigen::Vector3d(2.0, -7.0, 21.0), 1e-15));
}

TEST(LearningLaw, FromMatrixRejectsNonCausalOrNonSquare) {
  Eigen::MatrixXd upper = Eigen::MatrixXd::Identity(3, 3);
  upper(0, 2) = 0.5;
  try {
    LearningLaw::FromMatrix(upper);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("lower-triangular"));
    EXPECT_THAT(e.what(), HasSubstr("(0, 2)"));
  }
  EXPECT_THROW(LearningLaw::FromMatrix(Eigen::MatrixXd::Identity(3, 4)), std::invalid_argument);
  EXPECT_THROW(LearningLaw::FromMatrix(Eigen::MatrixXd()), std::invalid_argument);
  EXPECT_THROW(LearningLaw::FromColumn(Eigen::VectorXd()), std::invalid_argument);
}

TEST(LearningLaw, CorrectionRejectsWrongSize) {
  const LearningLaw law = LearningLaw::Alternating(1.0, 5);
  EXPECT_THROW(law.Correction(Eigen::VectorXd::Zero(4)), std::invalid_argument);
  EXPECT_THROW(LearningLaw::Integral(1.0, 0), std::invalid_argument);
  EXPECT_THROW(LearningLaw::AlternatingEigenvalue(0.66, 0.0, 5), std::invalid_argument);
}

// The laws of rules integral, alternating and alternating_eigenvalue, and a law from a column,
// store O(p): at p = 10^6 a dense L would be 8e12 bytes, so building one would throw
// std::bad_alloc (or exhaust the machine) instead of returning.
TEST(LearningLaw, StructuredLawsBuildWithoutADenseMatrix) {
  const int p = 1000000;
  EXPECT_EQ(LearningLaw::Integral(2.0, p).steps(), p);
  EXPECT_EQ(LearningLaw::Alternating(2.0, p).steps(), p);
  EXPECT_EQ(LearningLaw::AlternatingEigenvalue(0.66, 0.099, p).steps(), p);
  EXPECT_EQ(LearningLaw::FromColumn(Eigen::VectorXd::Ones(p)).steps(), p);
}

// At p = 10^5 the O(p) corrections take microseconds to milliseconds; the bound of a second
// only catches an O(p²) regression (10^10 operations), with room for a loaded machine.
// Each correction is checked against the rule written out naively: its first entries against
// a small-p law (L is causal, so they depend only on the first errors) and the naive sums, and
// entries at the far end against the rule's sum evaluated directly for that row.
TEST(LearningLaw, StructuredCorrectionsAtLargePMatchTheNaiveRule) {
  const int p = 100000, small = 60;
  const double gain = 0.34 / 0.077, lambda = 0.66, influence = 0.099;
  const Eigen::VectorXd e = RandomUniformVector(p, 13);
  const Eigen::VectorXd e_small = e.head(small);

  const auto start = std::chrono::steady_clock::now();
  const LearningLaw integral = LearningLaw::Integral(gain, p);
  const LearningLaw alternating = LearningLaw::Alternating(gain, p);
  const LearningLaw eigenvalue = LearningLaw::AlternatingEigenvalue(lambda, influence, p);
  const Eigen::VectorXd du_integral = integral.Correction(e);
  const Eigen::VectorXd du_alternating = alternating.Correction(e);
  const Eigen::VectorXd du_eigenvalue = eigenvalue.Correction(e);
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_LT(elapsed.count(), 1.0);

  // integral: φ e.
  EXPECT_EQ(du_integral, Eigen::VectorXd(gain * e));
  // alternating: the small law's matrix product and the alternating sum, then late rows.
  const LearningLaw alternating_small = LearningLaw::Alternating(gain, small);
  EXPECT_LT((du_alternating.head(small) - alternating_small.matrix() * e_small)
                .cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((du_alternating.head(small) - AlternatingSum(gain, e_small)).cwiseAbs().maxCoeff(),
            1e-12);
  for (int k : {p - 2, p - 1}) {
    double sum = 0.0;
    for (int m = 0; m <= k; ++m) sum += gain * (m % 2 == 0 ? 1.0 : -1.0) * e(k - m);
    EXPECT_NEAR(du_alternating(k), sum, 1e-9) << "k = " << k;
  }
  // alternating_eigenvalue: φ_k = (1 ∓ λ)/(C_i B_i) e(k+1), alternating from + at k = 0.
  const LearningLaw eigenvalue_small = LearningLaw::AlternatingEigenvalue(lambda, influence, small);
  EXPECT_LT((du_eigenvalue.head(small) - eigenvalue_small.matrix() * e_small)
                .cwiseAbs().maxCoeff(), 1e-14);
  for (int k : {0, 1, p - 2, p - 1}) {
    const double phi = (k % 2 == 0 ? 1.0 - lambda : 1.0 + lambda) / influence;
    EXPECT_NEAR(du_eigenvalue(k), phi * e(k), 1e-13) << "k = " << k;
  }
}

// A law from a column multiplies by its Toeplitz L without storing it: the same as the dense
// product of the matrix it stands for.
TEST(LearningLaw, FromColumnCorrectionEqualsTheDenseProduct) {
  const int p = 40;
  const Eigen::VectorXd column = RandomUniformVector(p, 17);
  const LearningLaw law = LearningLaw::FromColumn(column);
  const Eigen::MatrixXd L = law.matrix();
  for (int k = 0; k < p; ++k) {
    for (int l = 0; l < p; ++l) EXPECT_EQ(L(k, l), l <= k ? column(k - l) : 0.0);
  }
  const Eigen::VectorXd e = RandomUniformVector(p, 19);
  EXPECT_LT((law.Correction(e) - L * e).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(LearningGain, FromEigenvalueOrDirect) {
  LearningSpec learning;
  learning.eigenvalue = 0.66;
  AxisSpec axis;
  axis.input_influence = 0.099;
  EXPECT_NEAR(LearningGain(learning, axis), 0.34 / 0.099, 1e-13);
  axis.gain = 1.25;
  EXPECT_EQ(LearningGain(learning, axis), 1.25);
  AxisSpec unresolved;
  EXPECT_THROW(LearningGain(learning, unresolved), ScenarioError);
}

Scenario TwoAxisScenario(LearningRule rule) {
  Scenario scenario;
  scenario.sample_time = 0.02;
  scenario.duration = 1.0;  // p = 50
  scenario.learning.rule = rule;
  scenario.axes.resize(2);
  scenario.axes[0].input_influence = 0.099;
  scenario.axes[1].input_influence = 0.077;
  return scenario;
}

std::string ErrorOf(const Scenario& scenario, int axis) {
  try {
    MakeLearningLaw(scenario, axis);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(MakeLearningLaw, AlternatingFromScenario) {
  const Scenario scenario = TwoAxisScenario(LearningRule::kAlternating);
  ASSERT_EQ(scenario.steps(), 50);
  for (int i = 0; i < 2; ++i) {
    const double gain = 0.34 / *scenario.axes[i].input_influence;
    const LearningLaw law = MakeLearningLaw(scenario, i);
    EXPECT_TRUE(law.matrix().isApprox(AlternatingMatrixByHand(gain, 50), 1e-14));
  }
}

TEST(MakeLearningLaw, IntegralAndEigenvalueRules) {
  Scenario scenario = TwoAxisScenario(LearningRule::kIntegral);
  scenario.axes[1].gain = 4.0;
  EXPECT_TRUE(MakeLearningLaw(scenario, 0).matrix().isApprox(
      (0.34 / 0.099) * Eigen::MatrixXd::Identity(50, 50), 1e-14));
  EXPECT_TRUE(MakeLearningLaw(scenario, 1).matrix().isApprox(
      4.0 * Eigen::MatrixXd::Identity(50, 50), 0.0));
  scenario.learning.rule = LearningRule::kAlternatingEigenvalue;
  const LearningLaw law = MakeLearningLaw(scenario, 0);
  EXPECT_NEAR(law.matrix()(0, 0), 0.34 / 0.099, 1e-13);
  EXPECT_NEAR(law.matrix()(1, 1), 1.66 / 0.099, 1e-13);
}

TEST(MakeLearningLaw, MissingOrZeroInfluenceIsAnError) {
  Scenario scenario = TwoAxisScenario(LearningRule::kAlternating);
  scenario.source = "scenarios/example1.yaml";
  scenario.axes[0].input_influence.reset();
  EXPECT_THAT(ErrorOf(scenario, 0),
              HasSubstr("axes.0.input_influence: not resolved; give axes.0.input_influence or "
                        "axes.0.gain"));
  EXPECT_THAT(ErrorOf(scenario, 0), HasSubstr("scenarios/example1.yaml"));
  scenario.axes[1].input_influence = 0.0;
  EXPECT_THAT(ErrorOf(scenario, 1), HasSubstr("axes.1.input_influence"));
  scenario.axes[1].gain = 2.0;  // a direct gain needs no influence
  EXPECT_EQ(ErrorOf(scenario, 1), "(no error)");
  EXPECT_THROW(MakeLearningLaw(scenario, 2), ScenarioError);
}

TEST(MakeLearningLaw, MatrixRule) {
  Scenario scenario = TwoAxisScenario(LearningRule::kMatrix);
  EXPECT_THAT(ErrorOf(scenario, 0), HasSubstr("axes.0.learning_matrix"));

  scenario.axes[0].learning_matrix = Eigen::MatrixXd::Identity(3, 3);
  const std::string wrong_size = ErrorOf(scenario, 0);
  EXPECT_THAT(wrong_size, HasSubstr("axes.0.learning_matrix"));
  EXPECT_THAT(wrong_size, HasSubstr("50"));

  Eigen::MatrixXd L = AlternatingMatrixByHand(1.5, 50);
  L(3, 40) = 1.0;
  scenario.axes[0].learning_matrix = L;
  EXPECT_THAT(ErrorOf(scenario, 0), HasSubstr("lower-triangular"));

  L(3, 40) = 0.0;
  scenario.axes[0].learning_matrix = L;
  EXPECT_EQ(MakeLearningLaw(scenario, 0).matrix(), L);

  scenario.axes[1].learning_column = Eigen::VectorXd::Ones(49);
  EXPECT_THAT(ErrorOf(scenario, 1), HasSubstr("axes.1.learning_column"));
  Eigen::VectorXd column(50);
  for (int m = 0; m < 50; ++m) column(m) = (m % 2 == 0 ? 1.5 : -1.5);
  scenario.axes[1].learning_column = column;
  EXPECT_EQ(MakeLearningLaw(scenario, 1).matrix(), AlternatingMatrixByHand(1.5, 50));
}


TEST(LearningLaw, TransposedCorrectionAndDiagonalOfEveryForm) {
  // Lᵀ x and diag L against the matrix each law builds (the lifted analysis's Eᵀ needs them).
  const int p = 37;
  Eigen::MatrixXd lower = AlternatingMatrixByHand(0.7, p);
  lower.diagonal() = RandomUniformVector(p, 4);
  const std::vector<LearningLaw> laws = {
      LearningLaw::Integral(2.5, p), LearningLaw::Alternating(-1.25, p),
      LearningLaw::AlternatingEigenvalue(0.66, 0.099, p), LearningLaw::FromColumn(RandomUniformVector(p, 5)),
      LearningLaw::FromMatrix(lower)};
  const Eigen::VectorXd x = RandomUniformVector(p, 6);
  for (const LearningLaw& law : laws) {
    const Eigen::MatrixXd L = law.matrix();
    EXPECT_LT((law.TransposedCorrection(x) - L.transpose() * x).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_EQ(law.diagonal(), Eigen::VectorXd(L.diagonal()));
  }
  EXPECT_THROW(laws[1].TransposedCorrection(Eigen::VectorXd::Ones(p + 1)), std::invalid_argument);
}

}  // namespace
}  // namespace dlc
