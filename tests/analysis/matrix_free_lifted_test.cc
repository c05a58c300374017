// The matrix-free lifted analysis against the dense one (dlc/analysis/lifted_analysis.h), which builds
// P, L and E entry by entry: products, σ_max, spectral radius, conditions and transients on
// Example 1, the linearized robot (LTV) and the three-axis chain.

#include "dlc/analysis/matrix_free_lifted.h"

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/learning/learning_law.h"
#include "dlc/study/study.h"
#include "dlc/analysis/largest_eigenvalue.h"
#include "dlc/analysis/lifted_analysis.h"
#include "dlc/analysis/lifted_operator.h"
#include "tests/support/random_models.h"

namespace dlc {
namespace {

const std::string kScenarios = std::string(DLC_SOURCE_DIR) + "/scenarios/";

// A scenario's sampled model with its learning, both as matrices and as operators.
struct Case {
  std::string name;
  SampledLinearModel model;
  std::vector<Eigen::MatrixXd> dense_learning;
  std::vector<AxisLearningOperator> learning;
};

Case ScenarioCase(const std::string& file, const std::vector<std::string>& overrides) {
  const PreparedStudy study =
      PrepareStudy(LoadScenario(kScenarios + file, overrides), RefuseUnstable::kNever);
  Case c;
  c.name = file;
  for (const std::string& o : overrides) c.name += " " + o;
  c.model = study.plant->Linearize(study.scenario.learning.output);
  for (int i = 0; i < study.scenario.num_axes(); ++i) {
    c.dense_learning.push_back(MakeLearningLaw(study.scenario, i).matrix());
  }
  c.learning = LearningOperators(study.scenario);
  return c;
}

Eigen::VectorXd RandomVector(Eigen::Index size, unsigned seed) {
  std::mt19937 engine(seed);
  std::normal_distribution<double> normal;
  Eigen::VectorXd v(size);
  for (Eigen::Index i = 0; i < size; ++i) v(i) = normal(engine);
  return v;
}

double RelativeError(const Eigen::VectorXd& value, const Eigen::VectorXd& truth) {
  return (value - truth).norm() / truth.norm();
}

std::vector<Case> Cases() {
  return {
      ScenarioCase("example1.yaml", {"plant.coupling=0"}),
      ScenarioCase("example1.yaml", {"plant.coupling=0.5"}),
      ScenarioCase("example1.yaml", {"plant.coupling=5"}),
      ScenarioCase("example1.yaml", {"plant.coupling=5", "learning.rule=integral"}),
      ScenarioCase("example1.yaml", {"learning.rule=alternating_eigenvalue"}),
      // The linearized robot: A(k), B(k) vary along the trajectory (LTV), four states.
      ScenarioCase("example2.yaml", {"plant.model=linearized"}),
      ScenarioCase("example2.yaml", {"plant.model=linearized", "sample_time=0.02"}),
      ScenarioCase("example2.yaml", {"plant.model=nonlinear", "sample_time=0.04"}),
      ScenarioCase("three_axis_chain.yaml", {}),
      // The laws pd, lead and norm_optimal, every axis alike or each its own (axes.N.rule);
      // lead and norm_optimal are not causal: their ρ comes from E whole on both paths.
      ScenarioCase("example1.yaml", {"learning.rule=pd", "axes.0.derivative_gain=0.5",
                                     "axes.1.derivative_gain=-0.3"}),
      ScenarioCase("example1.yaml", {"axes.0.rule=lead", "axes.0.lead=2", "axes.0.gain=2",
                                     "axes.1.rule=norm_optimal", "axes.1.weight_r=0.01"}),
      ScenarioCase("example1.yaml", {"plant.coupling=5", "learning.rule=norm_optimal",
                                     "axes.0.weight_q=4", "axes.1.weight_r=0.001"}),
      // LTV: norm_optimal's P_0 is the whole block, not a Toeplitz column.
      ScenarioCase("example2.yaml", {"plant.model=linearized", "sample_time=0.05",
                                     "axes.0.rule=norm_optimal", "axes.0.weight_r=1e-4",
                                     "axes.1.rule=lead", "axes.1.lead=1"}),
  };
}

TEST(LiftedOperator, PlantProductsAreTheDenseLiftedPlant) {
  for (const Case& c : Cases()) {
    const Eigen::MatrixXd P = LiftedPlant(c.model);
    const Eigen::VectorXd x = RandomVector(P.cols(), 11);
    EXPECT_LT(RelativeError(LiftedPlantTimes(c.model, x), P * x), 1e-13) << c.name;
    EXPECT_LT(RelativeError(LiftedPlantTransposeTimes(c.model, x), P.transpose() * x), 1e-13)
        << c.name;
  }
}

TEST(LiftedOperator, TimeVaryingProductsColumnByColumn) {
  // Every column and row of a random LTV P: the products see each A(k), B(k) in its place.
  const SampledLinearModel model = test::RandomTimeVaryingModel(7, 3, 2, 5, 0.6);
  const Eigen::MatrixXd P = LiftedPlant(model);
  for (int j = 0; j < P.cols(); ++j) {
    const Eigen::VectorXd unit = Eigen::VectorXd::Unit(P.cols(), j);
    EXPECT_LT((LiftedPlantTimes(model, unit) - P.col(j)).cwiseAbs().maxCoeff(), 1e-14) << j;
    EXPECT_LT((LiftedPlantTransposeTimes(model, unit) - P.row(j).transpose()).cwiseAbs().maxCoeff(),
              1e-14)
        << j;
  }
}

TEST(LiftedOperator, DecoupledModelIsTheDecoupledLiftedPlant) {
  const Case c = ScenarioCase("three_axis_chain.yaml", {});
  const Eigen::MatrixXd P = LiftedPlant(c.model);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(LiftedPlant(DecoupledModel(c.model, i)).isApprox(DecoupledLiftedPlant(P, 3, i),
                                                                 1e-15))
        << i;
  }
  EXPECT_THROW(DecoupledModel(c.model, 3), std::invalid_argument);
}

TEST(LiftedOperator, ErrorAndLearningProductsAreTheDenseOnes) {
  for (const Case& c : Cases()) {
    const LiftedErrorOperator E(c.model, c.learning);
    const Eigen::MatrixXd L = LiftedLearning(c.dense_learning);
    const Eigen::MatrixXd dense = Eigen::MatrixXd::Identity(L.rows(), L.cols()) -
                                  LiftedPlant(c.model) * L;
    const Eigen::VectorXd x = RandomVector(L.cols(), 3);
    EXPECT_LT(RelativeError(E.LearningTimes(x), L * x), 1e-14) << c.name;
    EXPECT_LT(RelativeError(E.LearningTransposeTimes(x), L.transpose() * x), 1e-14) << c.name;
    EXPECT_LT(RelativeError(E.Times(x), dense * x), 1e-12) << c.name;
    EXPECT_LT(RelativeError(E.TransposeTimes(x), dense.transpose() * x), 1e-12) << c.name;
  }
}

TEST(LiftedOperator, RejectsMismatchedInputs) {
  const Case c = ScenarioCase("example1.yaml", {});
  EXPECT_THROW(LiftedErrorOperator(c.model, {c.learning[0]}), std::invalid_argument);
  std::vector<AxisLearningOperator> short_diagonal = c.learning;
  short_diagonal[1].diagonal.resize(3);
  EXPECT_THROW(LiftedErrorOperator(c.model, short_diagonal), std::invalid_argument);
  EXPECT_THROW(LiftedPlantTimes(c.model, Eigen::VectorXd::Zero(7)), std::invalid_argument);
  SampledLinearModel broken = c.model;
  broken.B[4] = Eigen::MatrixXd::Identity(3, 2);
  EXPECT_THROW(LiftedPlantTransposeTimes(broken, Eigen::VectorXd::Zero(100)),
               std::invalid_argument);
}

TEST(LargestEigenvalue, AgreesWithTheDenseEigensolver) {
  // A symmetric matrix with a tight cluster at the top: the hard case for Lanczos.
  const int n = 300;
  const Eigen::MatrixXd gaussian = RandomVector(n * n, 2).reshaped(n, n);
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(gaussian).householderQ();
  Eigen::VectorXd spectrum = Eigen::VectorXd::LinSpaced(n, 0.0, 1.0);
  spectrum(n - 2) = 1.0 - 1e-4;
  const Eigen::MatrixXd A = Q * spectrum.asDiagonal() * Q.transpose();
  const auto times = [&A](const Eigen::VectorXd& x) -> Eigen::VectorXd { return A * x; };
  const double truth = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues()(n - 1);

  const EigenvalueEstimate full = LargestEigenvalue(times, n);
  EXPECT_TRUE(full.converged);
  EXPECT_NEAR(full.value, truth, 1e-12);
  EXPECT_LE(std::abs(full.value - truth), full.residual + 1e-15);

  // A small basis restarts from its best Ritz vector and still gets there.
  LanczosOptions small;
  small.basis_size = 40;
  small.max_restarts = 200;
  small.relative_tolerance = 1e-10;
  const EigenvalueEstimate restarted = LargestEigenvalue(times, n, small);
  EXPECT_TRUE(restarted.converged);
  EXPECT_GT(restarted.products, 40);
  EXPECT_NEAR(restarted.value, truth, 1e-10);

  // Out of restarts: said so, not hidden.
  LanczosOptions starved;
  starved.basis_size = 3;
  starved.max_restarts = 0;
  EXPECT_FALSE(LargestEigenvalue(times, n, starved).converged);
}

TEST(LargestEigenvalue, SmallOperatorsAreExact) {
  const Eigen::Matrix3d A = (Eigen::Matrix3d() << 2, 1, 0, 1, 3, 1, 0, 1, 4).finished();
  const EigenvalueEstimate estimate =
      LargestEigenvalue([&A](const Eigen::VectorXd& x) -> Eigen::VectorXd { return A * x; }, 3);
  EXPECT_TRUE(estimate.converged);
  EXPECT_NEAR(estimate.value, 3.0 + std::sqrt(3.0), 1e-14);  // the closed form
  EXPECT_EQ(LargestEigenvalue([](const Eigen::VectorXd& x) { return x; }, 0).value, 0.0);
}

// The figures of both analyses side by side: σ_max to 1e-8 relative, the rest to rounding.
void ExpectSameAnalysis(const LiftedAnalysis& dense, const LiftedAnalysis& free,
                        const std::string& name) {
  EXPECT_NEAR(free.max_singular_value, dense.max_singular_value, 1e-8 * dense.max_singular_value)
      << name;
  EXPECT_LE(free.max_singular_value_bound, 1e-10) << name;
  EXPECT_NEAR(free.spectral_radius, dense.spectral_radius, 1e-9) << name;
  EXPECT_NEAR(free.coupled_condition_max, dense.coupled_condition_max, 1e-14) << name;
  EXPECT_NEAR(free.decoupled_condition_max, dense.decoupled_condition_max, 1e-14) << name;
  EXPECT_LT((free.coupled_condition - dense.coupled_condition).cwiseAbs().maxCoeff(), 1e-14)
      << name;
  ASSERT_EQ(free.axes.size(), dense.axes.size()) << name;
  for (size_t i = 0; i < dense.axes.size(); ++i) {
    const AxisAnalysis& d = dense.axes[i];
    const AxisAnalysis& f = free.axes[i];
    EXPECT_NEAR(f.max_singular_value, d.max_singular_value, 1e-8 * d.max_singular_value)
        << name << " axis " << i;
    EXPECT_NEAR(f.spectral_radius, d.spectral_radius, 1e-9) << name << " axis " << i;
    EXPECT_EQ(f.gain, d.gain) << name << " axis " << i;
    EXPECT_LT((f.condition - d.condition).cwiseAbs().maxCoeff(), 1e-14) << name << " axis " << i;
    EXPECT_EQ(f.E.size(), 0) << "no p x p matrix on the matrix-free path";
  }
  EXPECT_EQ(free.P.size() + free.L.size() + free.E.size(), 0);
}

TEST(MatrixFreeLifted, AgreesWithTheDenseAnalysis) {
  for (const Case& c : Cases()) {
    ExpectSameAnalysis(AnalyzeLifted(c.model, c.dense_learning),
                       AnalyzeLiftedMatrixFree(c.model, c.learning), c.name);
  }
}

TEST(MatrixFreeLifted, AgreesOnRandomTimeVaryingPlantsAndDenseLearning) {
  // Any causal L_i (rule matrix), through DenseLearningOperator.
  const SampledLinearModel model = test::RandomTimeVaryingModel(40, 3, 2, 17, 0.6);
  std::mt19937 engine(9);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<Eigen::MatrixXd> dense(2, Eigen::MatrixXd::Zero(40, 40));
  std::vector<AxisLearningOperator> operators;
  for (Eigen::MatrixXd& L : dense) {
    for (int k = 0; k < 40; ++k)
      for (int l = 0; l <= k; ++l) L(k, l) = uniform(engine) / (1 + k - l);
    operators.push_back(DenseLearningOperator(L));
  }
  ExpectSameAnalysis(AnalyzeLifted(model, dense), AnalyzeLiftedMatrixFree(model, operators),
                     "random LTV");
}

TEST(MatrixFreeLifted, AgreesAtLongerManeuvers) {
  // p = 400 (800 lifted entries) with a 60-vector basis: Lanczos must restart to get there.
  const Case c = ScenarioCase("example1.yaml", {"plant.coupling=5", "sample_time=0.0025"});
  MatrixFreeOptions small_basis;
  small_basis.basis_size = 60;
  ExpectSameAnalysis(AnalyzeLifted(c.model, c.dense_learning),
                     AnalyzeLiftedMatrixFree(c.model, c.learning, small_basis), c.name);
}

TEST(MatrixFreeLifted, TransientsAreTheDensePowers) {
  for (const Case& c : Cases()) {
    const LiftedAnalysis dense = AnalyzeLifted(c.model, c.dense_learning);
    const LiftedErrorOperator E(c.model, c.learning);
    const Eigen::VectorXd first = RandomVector(E.size(), 21);
    const std::vector<double> free = PredictedErrorNorms(
        [&E](const Eigen::VectorXd& e) { return E.Times(e); }, first, 30);
    ASSERT_EQ(free.size(), 30u);
    Eigen::VectorXd e = first;
    for (int j = 0; j < 30; ++j) {
      if (j > 0) e = dense.E * e;  // the j-th power, written out
      EXPECT_NEAR(free[j], e.norm(), 1e-10 * std::max(1.0, e.norm())) << c.name << " j " << j;
    }
  }
  EXPECT_THROW(PredictedErrorNorms([](const Eigen::VectorXd& e) { return e; },
                                   Eigen::VectorXd::Ones(2), -1),
               std::invalid_argument);
}

}  // namespace
}  // namespace dlc
