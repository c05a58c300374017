#include "dlc/plants/coupled_lti/coupled_lti_plant.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dlc/scenario/scenario.h"
#include "dlc/plants/plant.h"

namespace dlc {
namespace {

using ::testing::HasSubstr;

constexpr double kSampleTime = 0.02;
constexpr int kSteps = 50;

// Example 1 (paper-spec §3): two first-order subsystems, a enters A(0, 1).
CoupledLtiSpec Example1(double a) {
  CoupledLtiSpec spec;
  spec.subsystems = {{Eigen::MatrixXd::Constant(1, 1, 0.905), Eigen::MatrixXd::Ones(1, 1),
                      Eigen::MatrixXd::Constant(1, 1, 0.099)},
                     {Eigen::MatrixXd::Constant(1, 1, 0.923), Eigen::MatrixXd::Ones(1, 1),
                      Eigen::MatrixXd::Constant(1, 1, 0.077)}};
  spec.coupling = a;
  spec.coupling_matrix = Eigen::MatrixXd::Zero(2, 2);
  spec.coupling_matrix(0, 1) = 1.0;
  return spec;
}

// A deterministic, non-trivial input history: column k is u(k).
Eigen::MatrixXd TestInputs(int axes, int steps) {
  Eigen::MatrixXd u(axes, steps);
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < axes; ++i) u(i, k) = std::sin(0.3 * k + i) + 0.5 * (i + 1);
  }
  return u;
}

// Runs the plant from reset; column k of the result is y(k), k = 0 .. steps.
Eigen::MatrixXd Simulate(Plant& plant, const Eigen::MatrixXd& u) {
  plant.Reset();
  Eigen::MatrixXd y(plant.num_axes(), u.cols() + 1);
  auto record = [&](int k) {
    const std::vector<JointMeasurement> m = plant.Measure();
    for (int i = 0; i < plant.num_axes(); ++i) y(i, k) = m[i].position;
  };
  record(0);
  for (int k = 0; k < u.cols(); ++k) {
    plant.Step(u.col(k));
    record(k + 1);
  }
  return y;
}

// y(k) = Σ_{m<k} C A^(k-1-m) B u(m), from the Markov parameters C A^j B.
Eigen::MatrixXd MarkovResponse(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                               const Eigen::MatrixXd& C, const Eigen::MatrixXd& u) {
  const int steps = static_cast<int>(u.cols());
  std::vector<Eigen::MatrixXd> markov;
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(A.rows(), A.cols());
  for (int j = 0; j < steps; ++j) {
    markov.push_back(C * power * B);
    power = A * power;
  }
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(C.rows(), steps + 1);
  for (int k = 1; k <= steps; ++k) {
    for (int m = 0; m < k; ++m) y.col(k) += markov[k - 1 - m] * u.col(m);
  }
  return y;
}

TEST(CoupledLtiPlantTest, Example1MatchesMarkovParameters) {
  const double a = 0.5;
  CoupledLtiPlant plant(Example1(a), kSampleTime, kSteps);
  Eigen::MatrixXd A(2, 2), C(2, 2);
  A << 0.905, a, 0.0, 0.923;
  C << 0.099, 0.0, 0.0, 0.077;
  const Eigen::MatrixXd u = TestInputs(2, kSteps);
  const Eigen::MatrixXd expected = MarkovResponse(A, Eigen::MatrixXd::Identity(2, 2), C, u);
  const Eigen::MatrixXd y = Simulate(plant, u);
  EXPECT_LT((y - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff());
}

TEST(CoupledLtiPlantTest, UncoupledStepResponseMatchesScalarClosedForm) {
  CoupledLtiPlant plant(Example1(0.0), kSampleTime, kSteps);
  const Eigen::MatrixXd u = Eigen::MatrixXd::Ones(2, kSteps);
  const Eigen::MatrixXd y = Simulate(plant, u);
  const double pole[2] = {0.905, 0.923}, gain[2] = {0.099, 0.077};
  for (int i = 0; i < 2; ++i) {
    for (int k = 0; k <= kSteps; ++k) {
      // y_i(k) = c_i Σ_{m<k} a_i^(k-1-m) = c_i (1 - a_i^k) / (1 - a_i).
      const double expected = gain[i] * (1.0 - std::pow(pole[i], k)) / (1.0 - pole[i]);
      EXPECT_NEAR(y(i, k), expected, 1e-13) << "axis " << i << ", k " << k;
    }
  }
}

TEST(CoupledLtiPlantTest, CouplingReachesOnlyAxisZero) {
  const Eigen::MatrixXd u = TestInputs(2, kSteps);
  CoupledLtiPlant uncoupled(Example1(0.0), kSampleTime, kSteps);
  const Eigen::MatrixXd y0 = Simulate(uncoupled, u);
  for (double a : {0.5, 5.0}) {
    CoupledLtiPlant coupled(Example1(a), kSampleTime, kSteps);
    const Eigen::MatrixXd y = Simulate(coupled, u);
    for (int k = 0; k <= kSteps; ++k) EXPECT_EQ(y(1, k), y0(1, k)) << "a " << a << ", k " << k;
    EXPECT_GT((y.row(0) - y0.row(0)).cwiseAbs().maxCoeff(), 1e-3) << "a " << a;
  }
}

TEST(CoupledLtiPlantTest, LinearizeReturnsTheExactModelAtEveryStep) {
  const double a = 5.0;
  CoupledLtiPlant plant(Example1(a), kSampleTime, kSteps);
  const SampledLinearModel model = plant.Linearize(OutputKind::kPosition);
  Eigen::MatrixXd A(2, 2), C(2, 2);
  A << 0.905, a, 0.0, 0.923;
  C << 0.099, 0.0, 0.0, 0.077;
  ASSERT_EQ(model.steps(), kSteps);
  EXPECT_EQ(model.num_axes(), 2);
  EXPECT_EQ(model.num_states(), 2);
  for (int k = 0; k < kSteps; ++k) {
    EXPECT_TRUE(model.A[k].isApprox(A, 1e-15)) << k;
    EXPECT_TRUE(model.B[k].isApprox(Eigen::MatrixXd::Identity(2, 2), 1e-15)) << k;
  }
  EXPECT_TRUE(model.C.isApprox(C, 1e-15));
}

// What ResolveInputInfluences reads: C·B(0), the same as from the full model, without it.
TEST(CoupledLtiPlantTest, FirstStepInfluenceIsCBOfTheModel) {
  const CoupledLtiPlant plant(Example1(5.0), kSampleTime, kSteps);
  const SampledLinearModel model = plant.Linearize(OutputKind::kPosition);
  EXPECT_EQ(plant.FirstStepInfluence(OutputKind::kPosition), model.C * model.B.front());
  EXPECT_THROW(plant.FirstStepInfluence(OutputKind::kVelocity), std::invalid_argument);
}

TEST(CoupledLtiPlantTest, HasNoVelocityOutput) {
  CoupledLtiPlant plant(Example1(0.5), kSampleTime, kSteps);
  EXPECT_FALSE(plant.has_velocity());
  plant.Step(Eigen::Vector2d(1.0, 2.0));
  for (const JointMeasurement& m : plant.Measure()) EXPECT_TRUE(std::isnan(m.velocity));
  try {
    plant.Linearize(OutputKind::kVelocity);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("no velocity output; use learning.output=position"));
  }
}

TEST(CoupledLtiPlantTest, StateSpaceSubsystemsAreStackedBlockDiagonally) {
  // A second-order subsystem beside a first-order one; the coupling feeds x2 into x0.
  CoupledLtiSpec spec;
  Eigen::MatrixXd A0(2, 2), B0(2, 1), C0(1, 2);
  A0 << 0.9, 0.1, -0.2, 0.8;
  B0 << 0.0, 1.0;
  C0 << 1.0, 0.5;
  spec.subsystems = {{A0, B0, C0},
                     {Eigen::MatrixXd::Constant(1, 1, 0.7), Eigen::MatrixXd::Constant(1, 1, 2.0),
                      Eigen::MatrixXd::Constant(1, 1, 0.3)}};
  spec.coupling = 0.25;
  spec.coupling_matrix = Eigen::MatrixXd::Zero(3, 3);
  spec.coupling_matrix(0, 2) = 1.0;
  CoupledLtiPlant plant(spec, kSampleTime, 20);
  ASSERT_EQ(plant.num_axes(), 2);
  ASSERT_EQ(plant.num_states(), 3);

  Eigen::MatrixXd A(3, 3), B(3, 2), C(2, 3);
  A << 0.9, 0.1, 0.25, -0.2, 0.8, 0.0, 0.0, 0.0, 0.7;
  B << 0.0, 0.0, 1.0, 0.0, 0.0, 2.0;
  C << 1.0, 0.5, 0.0, 0.0, 0.0, 0.3;
  EXPECT_TRUE(plant.A().isApprox(A, 1e-15));
  EXPECT_TRUE(plant.B().isApprox(B, 1e-15));
  EXPECT_TRUE(plant.C().isApprox(C, 1e-15));

  const Eigen::MatrixXd u = TestInputs(2, 20);
  const Eigen::MatrixXd expected = MarkovResponse(A, B, C, u);
  EXPECT_LT((Simulate(plant, u) - expected).cwiseAbs().maxCoeff(),
            1e-12 * expected.cwiseAbs().maxCoeff());
}

TEST(CoupledLtiPlantTest, ResetReproducesMeasurementsBitForBit) {
  CoupledLtiPlant plant(Example1(5.0), kSampleTime, kSteps);
  const Eigen::MatrixXd u = TestInputs(2, kSteps);
  const Eigen::MatrixXd first = Simulate(plant, u);
  const Eigen::MatrixXd second = Simulate(plant, u);
  EXPECT_TRUE((first.array() == second.array()).all());
  EXPECT_EQ(plant.step(), kSteps);
  plant.Reset();
  EXPECT_EQ(plant.step(), 0);
  EXPECT_EQ(plant.Measure()[0].position, 0.0);
}

// The ScenarioError message of building `spec`, or "" when it builds.
std::string ConstructionError(const CoupledLtiSpec& spec) {
  try {
    CoupledLtiPlant plant(spec, kSampleTime, kSteps);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(CoupledLtiPlantTest, RejectsInconsistentDimensionsNamingTheKey) {
  CoupledLtiSpec spec = Example1(0.5);
  spec.coupling_matrix = Eigen::MatrixXd::Zero(3, 3);
  EXPECT_THAT(ConstructionError(spec),
              HasSubstr("plant.coupling_matrix: must be 2x2 (the total state dimension), got 3x3"));

  spec = Example1(0.5);
  spec.coupling_matrix.resize(0, 0);
  EXPECT_THAT(ConstructionError(spec), HasSubstr("plant.coupling_matrix: missing"));
  spec.coupling = 0.0;
  EXPECT_EQ(ConstructionError(spec), "");

  spec = Example1(0.5);
  spec.subsystems[1].B = Eigen::MatrixXd::Ones(1, 2);
  EXPECT_THAT(ConstructionError(spec), HasSubstr("plant.subsystems.1.B: must be 1x1"));

  spec = Example1(0.5);
  spec.subsystems[0].C = Eigen::MatrixXd::Ones(2, 1);
  EXPECT_THAT(ConstructionError(spec), HasSubstr("plant.subsystems.0.C: must be 1x1"));

  spec = Example1(0.5);
  spec.subsystems[0].A = Eigen::MatrixXd::Ones(1, 2);
  EXPECT_THAT(ConstructionError(spec), HasSubstr("plant.subsystems.0.A: must be square"));

  spec.subsystems.clear();
  EXPECT_THAT(ConstructionError(spec), HasSubstr("plant.subsystems:"));
}

Scenario Example1Scenario(int axes) {
  Scenario scenario;
  scenario.sample_time = kSampleTime;
  scenario.duration = 1.0;
  scenario.plant.type = PlantSpec::Type::kCoupledLti;
  scenario.plant.lti = Example1(0.5);
  scenario.axes.resize(axes);
  for (int i = 0; i < axes; ++i) scenario.axes[i].trajectory = Trajectory::Shape(i ? "s2" : "s1");
  return scenario;
}

TEST(CoupledLtiPlantTest, MakePlantBuildsItFromAScenario) {
  const std::unique_ptr<Plant> plant = MakePlant(Example1Scenario(2));
  ASSERT_NE(dynamic_cast<CoupledLtiPlant*>(plant.get()), nullptr);
  EXPECT_EQ(plant->num_axes(), 2);
  EXPECT_EQ(plant->steps(), kSteps);
  EXPECT_DOUBLE_EQ(plant->sample_time(), kSampleTime);
  EXPECT_DOUBLE_EQ(plant->Linearize(OutputKind::kPosition).A[0](0, 1), 0.5);
}

TEST(CoupledLtiPlantTest, MakePlantRejectsAxisCountMismatch) {
  try {
    MakePlant(Example1Scenario(3));
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("axes: the coupled_lti plant has 2 subsystems"));
    EXPECT_THAT(e.what(), HasSubstr("got 3"));
  }
}

}  // namespace
}  // namespace dlc
