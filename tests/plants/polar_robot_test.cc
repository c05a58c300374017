#include <algorithm>
#include <cmath>
#include <complex>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "dlc/scenario/scenario.h"
#include "dlc/scenario/trajectory.h"
#include "dlc/plants/plant.h"
#include "dlc/plants/polar_robot/polar_robot_dynamics.h"
#include "dlc/plants/polar_robot/polar_robot_plant.h"

namespace dlc {
namespace {

using ::testing::HasSubstr;
using Model = PolarRobotSpec::Model;
using State = PolarRobotDynamics::State;
using Input = PolarRobotDynamics::Input;

// paper-spec §4 parameters, written out here rather than taken from the defaults.
constexpr double kMassBase = 39.28, kMassLoad = 10.0, kOffset = 0.6, kInertia = 1.93;

PolarRobotSpec PaperSpec(Model model = Model::kNonlinear) {
  PolarRobotSpec spec;
  spec.model = model;
  spec.mass_base = kMassBase;
  spec.mass_load = kMassLoad;
  spec.load_offset = kOffset;
  spec.inertia = kInertia;
  spec.kp_r = 985.6;
  spec.kd_r = 443.5;
  spec.kp_theta = 450.9;
  spec.kd_theta = 182.2;
  spec.integration_tolerance = 1e-11;
  return spec;
}

// r*(t) = 0.4 + scale·s1(t), θ*(t) = scale·s2(t); scale 0 holds the robot still at r = 0.4.
Trajectory RDesired(double scale = 1.0) { return Trajectory::Shape("s1", 0.4, scale); }
Trajectory ThetaDesired(double scale = 1.0) { return Trajectory::Shape("s2", 0.0, scale); }

PolarRobotPlant MakeRobot(Model model, double sample_time, double scale = 1.0,
                          double tolerance = 1e-11) {
  PolarRobotSpec spec = PaperSpec(model);
  spec.integration_tolerance = tolerance;
  return PolarRobotPlant(spec, RDesired(scale), ThetaDesired(scale), sample_time,
                         static_cast<int>(std::lround(1.0 / sample_time)));
}

// The equations of motion of paper-spec §4 solved for the joint force and torque that move the
// robot exactly along (r*, θ*) — written independently of PolarRobotDynamics.
Input InverseDynamics(const Trajectory& r_desired, const Trajectory& theta_desired, double t) {
  const double r = r_desired.Position(t), r_dot = r_desired.Velocity(t),
               r_ddot = r_desired.Acceleration(t);
  const double theta_dot = theta_desired.Velocity(t), theta_ddot = theta_desired.Acceleration(t);
  const double moment = kMassBase * r + kMassLoad * (r + kOffset);
  const double inertia = kInertia + kMassBase * r * r + kMassLoad * (r + kOffset) * (r + kOffset);
  return {(kMassBase + kMassLoad) * r_ddot - moment * theta_dot * theta_dot,
          inertia * theta_ddot + 2.0 * moment * r_dot * theta_dot};
}

std::vector<double> SortedRealEigenvalues(const Eigen::MatrixXd& m) {
  const Eigen::VectorXcd eig = m.eigenvalues();
  std::vector<double> values;
  for (int i = 0; i < eig.size(); ++i) {
    EXPECT_NEAR(eig(i).imag(), 0.0, 1e-9);
    values.push_back(eig(i).real());
  }
  std::sort(values.begin(), values.end());
  return values;
}

TEST(PolarRobotTest, ServoGainsPlaceTheEigenvaluesAtTimeZero) {
  // Gains designed here for poles (−4, −5) on r and (−4.5, −5.5) on θ at r = 0.4 m:
  // s² + (kd/m) s + kp/m = (s + p1)(s + p2).
  const double m = kMassBase + kMassLoad;
  const double j0 =
      kInertia + kMassBase * 0.4 * 0.4 + kMassLoad * (0.4 + kOffset) * (0.4 + kOffset);
  PolarRobotSpec spec = PaperSpec();
  spec.kp_r = m * 4.0 * 5.0;
  spec.kd_r = m * (4.0 + 5.0);
  spec.kp_theta = j0 * 4.5 * 5.5;
  spec.kd_theta = j0 * (4.5 + 5.5);
  const PolarRobotDynamics designed(spec, RDesired(), ThetaDesired());
  const Eigen::MatrixXd a0 = designed.Linearization(0.0).A;
  // At rest at t = 0 the joints do not interact.
  EXPECT_EQ(a0.block(0, 2, 2, 2).norm(), 0.0);
  EXPECT_EQ(a0.block(2, 0, 2, 2).norm(), 0.0);
  const std::vector<double> expected = {-5.5, -5.0, -4.5, -4.0};
  const std::vector<double> eig = SortedRealEigenvalues(a0);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(eig[i], expected[i], 1e-6);

  // The paper's printed gains are these rounded to four digits: the poles move by < 0.02.
  const PolarRobotDynamics paper(PaperSpec(), RDesired(), ThetaDesired());
  const Eigen::MatrixXd p0 = paper.Linearization(0.0).A;
  const std::vector<double> r_eig = SortedRealEigenvalues(p0.topLeftCorner(2, 2));
  const std::vector<double> theta_eig = SortedRealEigenvalues(p0.bottomRightCorner(2, 2));
  EXPECT_NEAR(r_eig[0], -5.0, 0.02);
  EXPECT_NEAR(r_eig[1], -4.0, 0.02);
  EXPECT_NEAR(theta_eig[0], -5.5, 0.02);
  EXPECT_NEAR(theta_eig[1], -4.5, 0.02);
}

TEST(PolarRobotTest, DesiredInputIsTheInverseDynamicsAndBalancesTheDisturbance) {
  const PolarRobotDynamics robot(PaperSpec(), RDesired(), ThetaDesired());
  for (double t = 0.0; t <= 1.0; t += 0.0137) {
    const Input expected = InverseDynamics(RDesired(), ThetaDesired(), t);
    EXPECT_LT((robot.DesiredInput(t) - expected).norm(), 1e-12 * (1.0 + expected.norm())) << t;
    // f(x*, u*) = ẋ*, and f is affine in u, so w_c = −B_c u*.
    const AffineLinearMap c = robot.Linearization(t);
    EXPECT_LT((c.w + c.B * expected).norm(), 1e-12 * (1.0 + c.w.norm())) << t;
  }
}

TEST(PolarRobotTest, InverseDynamicsInputKeepsTheNonlinearRobotOnTheTrajectory) {
  const PolarRobotDynamics robot(PaperSpec(), RDesired(), ThetaDesired());
  const auto feedforward = [](double t) { return InverseDynamics(RDesired(), ThetaDesired(), t); };
  State x = robot.DesiredState(0.0);
  for (int k = 0; k < 20; ++k) {
    x = robot.Integrate(x, k * 0.05, (k + 1) * 0.05, feedforward, 1e-12);
    EXPECT_LT((x - robot.DesiredState((k + 1) * 0.05)).cwiseAbs().maxCoeff(), 1e-8) << k;
  }
}

TEST(PolarRobotTest, ContinuousJacobiansMatchFiniteDifferences) {
  const PolarRobotDynamics robot(PaperSpec(), RDesired(), ThetaDesired());
  for (double t : {0.13, 0.37, 0.5, 0.62, 0.91}) {
    const State xd = robot.DesiredState(t);
    const Input ud = InverseDynamics(RDesired(), ThetaDesired(), t);
    const AffineLinearMap c = robot.Linearization(t);
    const double h = 1e-6;
    for (int j = 0; j < 4; ++j) {
      const State dx = h * State::Unit(j);
      const State column =
          (robot.Derivative(t, xd + dx, ud) - robot.Derivative(t, xd - dx, ud)) / (2.0 * h);
      EXPECT_LT((column - c.A.col(j)).cwiseAbs().maxCoeff(), 1e-6) << "t " << t << " col " << j;
    }
    for (int j = 0; j < 2; ++j) {
      const Input du = Input::Unit(j);
      const State column =
          (robot.Derivative(t, xd, ud + du) - robot.Derivative(t, xd, ud - du)) / 2.0;
      EXPECT_LT((column - c.B.col(j)).cwiseAbs().maxCoeff(), 1e-12) << "t " << t << " col " << j;
    }
  }
}

// The nonlinear map (x(kT), v) ↦ x((k+1)T) under u*(t) + v, v held over the sample.
State OneStep(const PolarRobotDynamics& robot, double t0, double t1, const State& x,
              const Input& v) {
  const Trajectory r_desired = RDesired(), theta_desired = ThetaDesired();
  const auto input = [&](double t) -> Input {
    return InverseDynamics(r_desired, theta_desired, t) + v;
  };
  return robot.Integrate(x, t0, t1, input, 1e-13);
}

TEST(PolarRobotTest, SampledModelMatchesFiniteDifferencesOfTheNonlinearOneStepMap) {
  for (double sample_time : {0.1, 0.05}) {
    const PolarRobotPlant plant = MakeRobot(Model::kNonlinear, sample_time);
    const PolarRobotDynamics& robot = plant.dynamics();
    const SampledLinearModel model = plant.Linearize(OutputKind::kPosition);
    for (int k = 0; k < model.steps(); ++k) {
      const double t0 = k * sample_time, t1 = (k + 1) * sample_time;
      const State xk = robot.DesiredState(t0);
      Eigen::Matrix4d a_fd;
      Eigen::Matrix<double, 4, 2> b_fd;
      const double hx = 1e-4, hu = 1.0;  // well above the integration noise
      for (int j = 0; j < 4; ++j) {
        const State dx = hx * State::Unit(j);
        a_fd.col(j) = (OneStep(robot, t0, t1, xk + dx, Input::Zero()) -
                       OneStep(robot, t0, t1, xk - dx, Input::Zero())) /
                      (2.0 * hx);
      }
      for (int j = 0; j < 2; ++j) {
        const Input du = hu * Input::Unit(j);
        b_fd.col(j) =
            (OneStep(robot, t0, t1, xk, du) - OneStep(robot, t0, t1, xk, -du)) / (2.0 * hu);
      }
      EXPECT_LT((a_fd - model.A[k]).cwiseAbs().maxCoeff(), 1e-6)
          << "T " << sample_time << " k " << k;
      EXPECT_LT((b_fd - model.B[k]).cwiseAbs().maxCoeff(), 1e-6 * model.B[k].cwiseAbs().maxCoeff())
          << "T " << sample_time << " k " << k;
    }
  }
}

// Max over the maneuver of |C (nonlinear − linear)| for inputs u*(t) + ε v(k): the nonlinear
// deviation from x* against the sampled model's prediction A(k) δx + B(k) ε v(k).
double LinearPredictionMismatch(const PolarRobotPlant& plant, double epsilon) {
  const PolarRobotDynamics& robot = plant.dynamics();
  const SampledLinearModel model = plant.Linearize(OutputKind::kPosition);
  const double T = plant.sample_time();
  State x = robot.DesiredState(0.0);
  Eigen::Vector4d dx_linear = Eigen::Vector4d::Zero();
  double mismatch = 0.0;
  for (int k = 0; k < plant.steps(); ++k) {
    const Input v = epsilon * Input(40.0 * std::sin(1.3 * k + 0.5), 25.0 * std::cos(0.7 * k));
    x = OneStep(robot, k * T, (k + 1) * T, x, v);
    dx_linear = model.A[k] * dx_linear + model.B[k] * v;
    const Eigen::Vector4d dx_nonlinear = x - robot.DesiredState((k + 1) * T);
    mismatch = std::max(mismatch, (model.C * (dx_nonlinear - dx_linear)).cwiseAbs().maxCoeff());
  }
  return mismatch;
}

TEST(PolarRobotTest, LinearPredictionErrorShrinksLikeEpsilonSquared) {
  const PolarRobotPlant plant = MakeRobot(Model::kNonlinear, 0.1);
  const double large = LinearPredictionMismatch(plant, 1.0);
  const double small = LinearPredictionMismatch(plant, 0.5);
  const double smaller = LinearPredictionMismatch(plant, 0.25);
  EXPECT_GT(large, 1e-9);  // well above the integration error
  EXPECT_GT(large / small, 3.0);
  EXPECT_GT(small / smaller, 3.0);
  EXPECT_LT(large / small, 5.0);
}

TEST(PolarRobotTest, DiscretizationAtRestMatchesTheMatrixExponential) {
  const double T = 0.1;
  const PolarRobotPlant plant = MakeRobot(Model::kLinearized, T, /*scale=*/0.0);
  const AffineLinearMap c = plant.dynamics().Linearization(0.0);
  // exp([[A_c, B_c], [0, 0]] T) = [[A, B], [0, I]] for constant coefficients.
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(6, 6);
  augmented.topLeftCorner(4, 4) = c.A * T;
  augmented.topRightCorner(4, 2) = c.B * T;
  const Eigen::MatrixXd e = augmented.exp();
  for (int k = 0; k < plant.steps(); ++k) {
    const AffineLinearMap& sample = plant.sampled_linearization()[k];
    EXPECT_LT((sample.A - e.topLeftCorner(4, 4)).cwiseAbs().maxCoeff(), 1e-10) << k;
    EXPECT_LT((sample.B - e.topRightCorner(4, 2)).cwiseAbs().maxCoeff(), 1e-12) << k;
    EXPECT_LT(sample.w.cwiseAbs().maxCoeff(), 1e-15) << k;
  }
}

// What ResolveInputInfluences reads: C·B(0), the same as from the full model, without it.
TEST(PolarRobotTest, FirstStepInfluenceIsCBOfTheModel) {
  const PolarRobotPlant plant = MakeRobot(Model::kNonlinear, 0.1);
  for (OutputKind output : {OutputKind::kPosition, OutputKind::kVelocity}) {
    const SampledLinearModel model = plant.Linearize(output);
    EXPECT_EQ(plant.FirstStepInfluence(output), model.C * model.B.front());
  }
}

TEST(PolarRobotTest, DiscretizationMatchesAProductOfMidpointExponentials) {
  // A second method: freeze the coefficients at the midpoint of each of many sub-intervals and
  // compose the exact sub-interval maps (second order in the sub-interval length).
  const double T = 0.1;
  const int substeps = 2000;
  const PolarRobotPlant plant = MakeRobot(Model::kLinearized, T);
  for (int k : {0, 3, 5, 9}) {
    Eigen::MatrixXd composed =
        Eigen::MatrixXd::Identity(7, 7);  // [[A, B, w], [0, I, 0], [0, 0, 1]]
    const double h = T / substeps;
    for (int s = 0; s < substeps; ++s) {
      const AffineLinearMap c = plant.dynamics().Linearization(k * T + (s + 0.5) * h);
      Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(7, 7);
      augmented.topLeftCorner(4, 4) = c.A * h;
      augmented.block(0, 4, 4, 2) = c.B * h;
      augmented.block(0, 6, 4, 1) = c.w * h;
      composed = augmented.exp() * composed;
    }
    const AffineLinearMap& sample = plant.sampled_linearization()[k];
    const auto relative = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
      return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
    };
    EXPECT_LT(relative(sample.A, composed.topLeftCorner(4, 4)), 1e-6) << k;
    EXPECT_LT(relative(sample.B, composed.block(0, 4, 4, 2)), 1e-6) << k;
    EXPECT_LT(relative(sample.w, composed.block(0, 6, 4, 1)), 1e-6) << k;
  }
}

// Runs `plant` from reset with the inputs in the columns of u; column k of the result holds
// [r, ṙ, θ, θ̇] at step k.
Eigen::MatrixXd Simulate(Plant& plant, const Eigen::MatrixXd& u) {
  plant.Reset();
  Eigen::MatrixXd y(4, u.cols() + 1);
  auto record = [&](int k) {
    const std::vector<JointMeasurement> m = plant.Measure();
    y.col(k) << m[0].position, m[0].velocity, m[1].position, m[1].velocity;
  };
  record(0);
  for (int k = 0; k < u.cols(); ++k) {
    plant.Step(u.col(k));
    record(k + 1);
  }
  return y;
}

Eigen::MatrixXd TestInputs(int steps, double scale) {
  Eigen::MatrixXd u(2, steps);
  for (int k = 0; k < steps; ++k) u.col(k) << 30.0 * std::sin(0.9 * k), 20.0 * std::cos(0.4 * k);
  return scale * u;
}

TEST(PolarRobotTest, LinearizedPlantMatchesNonlinearPlantToSecondOrderInTheManeuverSize) {
  // Scaling the maneuver and the inputs by α scales the deviation from x* by α; the two
  // models then differ by O(α²). This checks w(k) and the whole stepping path.
  const auto mismatch = [](double alpha) {
    PolarRobotPlant nonlinear = MakeRobot(Model::kNonlinear, 0.1, alpha);
    PolarRobotPlant linearized = MakeRobot(Model::kLinearized, 0.1, alpha);
    const Eigen::MatrixXd u = TestInputs(nonlinear.steps(), alpha);
    return (Simulate(nonlinear, u) - Simulate(linearized, u)).cwiseAbs().maxCoeff();
  };
  const double large = mismatch(0.2), small = mismatch(0.1), smaller = mismatch(0.05);
  EXPECT_GT(large, 1e-9);
  EXPECT_GT(large / small, 3.0);
  EXPECT_GT(small / smaller, 3.0);
}

TEST(PolarRobotTest, NonlinearIntegrationAgreesWithAHundredTimesTighterTolerance) {
  for (double sample_time : {0.1, 0.05}) {
    PolarRobotPlant nominal = MakeRobot(Model::kNonlinear, sample_time, 1.0, 1e-11);
    PolarRobotPlant tight = MakeRobot(Model::kNonlinear, sample_time, 1.0, 1e-13);
    for (double input_scale : {0.0, 1.0}) {
      const Eigen::MatrixXd u = TestInputs(nominal.steps(), input_scale);
      const Eigen::MatrixXd y = Simulate(nominal, u), y_tight = Simulate(tight, u);
      for (int channel = 0; channel < 4; ++channel) {
        const double size = y_tight.row(channel).cwiseAbs().maxCoeff();
        EXPECT_LE((y.row(channel) - y_tight.row(channel)).cwiseAbs().maxCoeff(), 1e-8 * size)
            << "T " << sample_time << " channel " << channel;
      }
    }
  }
}

TEST(PolarRobotTest, BothModelsShareTheSampledModelAndMeasureVelocities) {
  const PolarRobotPlant nonlinear = MakeRobot(Model::kNonlinear, 0.1);
  const PolarRobotPlant linearized = MakeRobot(Model::kLinearized, 0.1);
  EXPECT_TRUE(nonlinear.has_velocity());
  EXPECT_TRUE(linearized.has_velocity());
  EXPECT_EQ(nonlinear.num_axes(), 2);
  const SampledLinearModel a = nonlinear.Linearize(OutputKind::kPosition);
  const SampledLinearModel b = linearized.Linearize(OutputKind::kPosition);
  ASSERT_EQ(a.steps(), 10);
  ASSERT_EQ(b.steps(), 10);
  for (int k = 0; k < a.steps(); ++k) {
    EXPECT_EQ(a.A[k], b.A[k]);
    EXPECT_EQ(a.B[k], b.B[k]);
  }
  Eigen::MatrixXd position(2, 4), velocity(2, 4);
  position << 1, 0, 0, 0, 0, 0, 1, 0;
  velocity << 0, 1, 0, 0, 0, 0, 0, 1;
  EXPECT_EQ(a.C, position);
  EXPECT_EQ(nonlinear.Linearize(OutputKind::kVelocity).C, velocity);
}

TEST(PolarRobotTest, StartsOnTheTrajectoryAtRest) {
  for (Model model : {Model::kNonlinear, Model::kLinearized}) {
    PolarRobotPlant plant = MakeRobot(model, 0.1);
    plant.Step(Eigen::Vector2d(5.0, -3.0));
    plant.Reset();
    const std::vector<JointMeasurement> m = plant.Measure();
    EXPECT_EQ(m[0].position, 0.4);
    EXPECT_EQ(m[0].velocity, 0.0);
    EXPECT_EQ(m[1].position, 0.0);
    EXPECT_EQ(m[1].velocity, 0.0);
  }
}

TEST(PolarRobotTest, ResetReproducesMeasurementsBitForBit) {
  for (Model model : {Model::kNonlinear, Model::kLinearized}) {
    PolarRobotPlant plant = MakeRobot(model, 0.05);
    const Eigen::MatrixXd u = TestInputs(plant.steps(), 1.0);
    const Eigen::MatrixXd first = Simulate(plant, u);
    const Eigen::MatrixXd second = Simulate(plant, u);
    EXPECT_TRUE((first.array() == second.array()).all());
  }
}

Scenario RobotScenario(Model model, double sample_time, int axes) {
  Scenario scenario;
  scenario.sample_time = sample_time;
  scenario.duration = 1.0;
  scenario.plant.type = PlantSpec::Type::kPolarRobot;
  scenario.plant.robot = PaperSpec(model);
  scenario.axes.resize(axes);
  for (int i = 0; i < axes; ++i) scenario.axes[i].trajectory = i == 0 ? RDesired() : ThetaDesired();
  return scenario;
}

TEST(PolarRobotTest, MakePlantUsesTheAxesTrajectoriesAsServoReferences) {
  Scenario scenario = RobotScenario(Model::kLinearized, 0.05, 2);
  const Trajectory r_desired = Trajectory::Shape("s2", 0.5, 0.3);
  const Trajectory theta_desired = Trajectory::Shape("s1", -0.2, 2.0);
  scenario.axes[0].trajectory = r_desired;
  scenario.axes[1].trajectory = theta_desired;
  const std::unique_ptr<Plant> plant = MakePlant(scenario);
  const auto* robot = dynamic_cast<const PolarRobotPlant*>(plant.get());
  ASSERT_NE(robot, nullptr);
  EXPECT_EQ(plant->steps(), 20);
  EXPECT_DOUBLE_EQ(plant->sample_time(), 0.05);
  for (double t : {0.0, 0.1, 0.45, 0.8}) {
    const State xd = robot->dynamics().DesiredState(t);
    EXPECT_EQ(xd(0), r_desired.Position(t));
    EXPECT_EQ(xd(1), r_desired.Velocity(t));
    EXPECT_EQ(xd(2), theta_desired.Position(t));
    EXPECT_EQ(xd(3), theta_desired.Velocity(t));
  }
  const std::vector<JointMeasurement> start = plant->Measure();
  EXPECT_EQ(start[0].position, 0.5);
  EXPECT_EQ(start[1].position, -0.2);
}

TEST(PolarRobotTest, MakePlantRejectsBadScenarios) {
  try {
    MakePlant(RobotScenario(Model::kNonlinear, 0.1, 3));
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("axes: polar_robot needs 2 axes (r, θ), got 3"));
  }
  Scenario scenario = RobotScenario(Model::kNonlinear, 0.1, 2);
  scenario.plant.robot.mass_load = -1.0;
  try {
    MakePlant(scenario);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("plant.mass_load: must be >= 0 (got -1)"));
  }
  scenario.plant.robot.mass_load = 0.0;  // no load: a valid robot
  EXPECT_EQ(MakePlant(scenario)->num_axes(), 2);
  scenario.plant.robot.integration_tolerance = 0.01;
  try {
    MakePlant(scenario);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("plant.integration_tolerance: must be in (0, 1e-3) (got 0.01)"));
  }
}

TEST(PolarRobotTest, InputInfluenceAndFeedbackOnlyTrackingError) {
  // C·B(0) of the position output, against the frozen-coefficient closed form for r at t = 0
  // (its coefficients barely move during the first sample: θ̇*² ≪ kp_r / m).
  const double m = kMassBase + kMassLoad;
  for (double T : {0.1, 0.05}) {
    const PolarRobotPlant plant = MakeRobot(Model::kNonlinear, T);
    const SampledLinearModel model = plant.Linearize(OutputKind::kPosition);
    const Eigen::Vector2d cb = (model.C * model.B[0]).diagonal();
    const Eigen::MatrixXd a0 = plant.dynamics().Linearization(0.0).A;
    const std::vector<double> p = SortedRealEigenvalues(a0.topLeftCorner(2, 2));
    // ∫_0^T Φ_12(τ) dτ / m with Φ_12 = (e^{p1 τ} − e^{p0 τ}) / (p1 − p0).
    const double frozen =
        ((std::exp(p[1] * T) - 1.0) / p[1] - (std::exp(p[0] * T) - 1.0) / p[0]) / (p[1] - p[0]) / m;
    EXPECT_NEAR(cb(0), frozen, 0.01 * frozen) << T;
    EXPECT_GT(cb(1), 0.0);
    std::cout << "T = " << T << ": C·B(0) diagonal = [" << cb(0) << ", " << cb(1) << "]\n";
  }
  // Repetition 1 (feedback only, u = 0) at T = 0.1: both models track alike.
  double error[2][2];
  for (Model model : {Model::kNonlinear, Model::kLinearized}) {
    PolarRobotPlant plant = MakeRobot(model, 0.1);
    const Eigen::MatrixXd y = Simulate(plant, Eigen::MatrixXd::Zero(2, plant.steps()));
    const int which = model == Model::kNonlinear ? 0 : 1;
    for (int axis = 0; axis < 2; ++axis) {
      const Trajectory desired = axis == 0 ? RDesired() : ThetaDesired();
      const Eigen::VectorXd target = desired.SamplePositions(0.1, plant.steps());
      error[which][axis] =
          (target.tail(plant.steps()) - y.row(2 * axis).tail(plant.steps()).transpose())
              .cwiseAbs()
              .maxCoeff();
    }
    std::cout << (which == 0 ? "nonlinear" : "linearized") << " repetition 1 max |e|: r "
              << error[which][0] << " m, θ " << error[which][1] << " rad\n";
  }
  for (int axis = 0; axis < 2; ++axis) {
    EXPECT_GT(error[0][axis], 1e-3);
    EXPECT_NEAR(error[1][axis], error[0][axis], 0.2 * error[0][axis]) << axis;
  }
}

}  // namespace
}  // namespace dlc
