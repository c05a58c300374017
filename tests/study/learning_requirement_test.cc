// The analysis of Q-filtered learning, M = Q(I − L P), against a dense M built here from the
// lifted matrices; its predicted errors against a run; and learning.require's refusals.
#include "dlc/study/learning_requirement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "dlc/analysis/lifted_analysis.h"
#include "dlc/learning/learning_law.h"
#include "dlc/study/study.h"

namespace dlc {
namespace {

const std::string kExample1 = std::string(DLC_SOURCE_DIR) + "/scenarios/example1.yaml";
const std::vector<std::string> kFilters = {"axes.0.q_filter.order=2", "axes.0.q_filter.cutoff=0.3",
                                           "axes.1.q_filter.taps=[0.25,0.5,0.25]"};

// Q as a dense lifted matrix: each axis's filter as p×p (filtfilt of the unit vectors) placed
// on the entries k·m + i.
Eigen::MatrixXd DenseQ(const Scenario& scenario) {
  const int p = scenario.steps(), m = scenario.num_axes();
  Eigen::MatrixXd q = Eigen::MatrixXd::Identity(p * m, p * m);
  for (int i = 0; i < m; ++i) {
    if (!scenario.axes[i].q_filter) continue;
    const Eigen::MatrixXd axis = ZeroPhaseFilter(scenario.axes[i].q_filter->Filter()).Matrix(p);
    for (int k = 0; k < p; ++k) {
      for (int l = 0; l < p; ++l) q(k * m + i, l * m + i) = axis(k, l);
    }
  }
  return q;
}

struct Dense {
  Eigen::MatrixXd M;
  double rho, sigma;
};

Dense DenseAnalysis(const Scenario& scenario, const Plant& plant) {
  const SampledLinearModel model = plant.Linearize(scenario.learning.output);
  std::vector<Eigen::MatrixXd> laws;
  for (int i = 0; i < scenario.num_axes(); ++i) laws.push_back(MakeLearningLaw(scenario, i).matrix());
  const Eigen::MatrixXd P = LiftedPlant(model), L = LiftedLearning(laws);
  Dense dense;
  dense.M = DenseQ(scenario) * (Eigen::MatrixXd::Identity(P.rows(), P.rows()) - L * P);
  dense.rho = Eigen::EigenSolver<Eigen::MatrixXd>(dense.M, false).eigenvalues().cwiseAbs().maxCoeff();
  dense.sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(dense.M).singularValues()(0);
  return dense;
}

TEST(QFilteredAnalysis, EqualsTheDenseQTimesIMinusLP) {
  for (const double coupling : {0.0, 0.5, 5.0}) {
    SCOPED_TRACE("a = " + std::to_string(coupling));
    std::vector<std::string> overrides = kFilters;
    overrides.push_back("plant.coupling=" + std::to_string(coupling));
    const PreparedStudy study = PrepareStudy(LoadScenario(kExample1, overrides), RefuseUnstable::kNever);
    const Dense dense = DenseAnalysis(study.scenario, *study.plant);
    const QFilteredInputOperator m = QFilteredOperatorOf(study.scenario, *study.plant);

    Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(m.size(), -1.0, 2.0).array().sin();
    EXPECT_LE((m.Times(x) - dense.M * x).norm(), 1e-12 * dense.M.norm() * x.norm());
    EXPECT_LE((m.TransposeTimes(x) - dense.M.transpose() * x).norm(),
              1e-12 * dense.M.norm() * x.norm());

    const QFilteredAnalysis analysis = AnalyzeQFiltered(m);
    EXPECT_FALSE(analysis.spectral_radius_is_bound);
    EXPECT_NEAR(analysis.spectral_radius, dense.rho, 1e-10 * std::max(1.0, dense.rho));
    EXPECT_TRUE(analysis.max_singular_value_settled);
    EXPECT_NEAR(analysis.max_singular_value, dense.sigma, 1e-8 * dense.sigma);
  }
}

TEST(QFilteredAnalysis, PredictsTheErrorsOfAQFilteredRun) {
  std::vector<std::string> overrides = kFilters;
  overrides.push_back("repetitions=15");
  PreparedStudy study = PrepareStudy(LoadScenario(kExample1, overrides), RefuseUnstable::kNever);
  const QFilteredInputOperator m = QFilteredOperatorOf(study.scenario, *study.plant);
  const Scenario scenario = study.scenario;
  const RunRecord run = RunPreparedStudy(std::move(study));
  const int p = scenario.steps(), axes = scenario.num_axes();
  ASSERT_EQ(run.repetitions.size(), 15u);
  Eigen::VectorXd u1(p * axes), e1(p * axes);
  for (int i = 0; i < axes; ++i) {
    const AxisRepetitionReport& first = run.repetitions[0][i];
    for (int k = 0; k < p; ++k) {
      u1(k * axes + i) = first.input(k);
      e1(k * axes + i) = first.desired(k + 1) - first.output(k + 1);
    }
  }
  const std::vector<double> predicted = PredictedQFilteredErrorNorms(m, u1, e1, 15);
  for (int j = 0; j < 15; ++j) {
    double squares = 0.0;
    for (const AxisRepetitionReport& axis : run.repetitions[j]) {
      squares += p * axis.rms_error * axis.rms_error;
    }
    EXPECT_NEAR(predicted[j], std::sqrt(squares), 1e-9 * predicted[0]) << "repetition " << j + 1;
  }
}

std::string RefusalOf(const std::vector<std::string>& overrides) {
  try {
    PrepareStudy(LoadScenario(kExample1, overrides));
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(LearningRequire, RefusesARunThatDoesNotMeetItInOneLineWithTheNumber) {
  // Example 1: ρ(E) = 0.66 but σ_max(E) = 10.85.
  EXPECT_EQ(RefusalOf({"learning.require=asymptotic"}), "");
  const std::string monotonic = RefusalOf({"learning.require=monotonic"});
  EXPECT_EQ(monotonic.find('\n'), std::string::npos) << monotonic;
  EXPECT_NE(monotonic.find("learning.require: monotonic, but σ_max(I - PL) = 10.8"),
            std::string::npos)
      << monotonic;
  const std::string diverging = RefusalOf({"learning.require=asymptotic", "axes.0.gain=25"});
  EXPECT_NE(diverging.find("learning.require: asymptotic, but the spectral radius of I - PL is"),
            std::string::npos)
      << diverging;
  EXPECT_NE(diverging.find(">= 1: learning diverges"), std::string::npos) << diverging;

  std::vector<std::string> filtered = kFilters;
  filtered.push_back("learning.require=monotonic");
  const std::string with_q = RefusalOf(filtered);
  const PreparedStudy study = PrepareStudy(LoadScenario(kExample1, kFilters), RefuseUnstable::kNever);
  const QFilteredAnalysis analysis = AnalyzeQFiltered(QFilteredOperatorOf(study.scenario, *study.plant));
  if (analysis.max_singular_value < 1.0) {
    EXPECT_EQ(with_q, "");
  } else {
    EXPECT_NE(with_q.find("monotonic, but σ_max(Q(I - LP)) = "), std::string::npos) << with_q;
  }
  // The analysis itself is never refused.
  EXPECT_NO_THROW(PrepareStudy(LoadScenario(kExample1, {"learning.require=monotonic"}),
                               RefuseUnstable::kNever));
}

TEST(LearningRequire, AMonotonicRunStarts) {
  // Integral learning of decoupled first-order axes: I − P L is lower-triangular with a small
  // gain, and σ_max < 1.
  EXPECT_EQ(RefusalOf({"learning.require=monotonic", "plant.coupling=0", "learning.rule=integral",
                       "learning.eigenvalue=0.99"}),
            "");
}

TEST(LearningRequire, BadValuesAreRefusedNamingTheChoices) {
  try {
    LoadScenario(kExample1, {"learning.require=always"});
    FAIL();
  } catch (const ScenarioError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("learning.require"), std::string::npos) << message;
    EXPECT_NE(message.find("monotonic"), std::string::npos) << message;
    EXPECT_NE(message.find("asymptotic"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace dlc
