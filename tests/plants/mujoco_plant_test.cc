// The mujoco plant (dlc/plants/mujoco/mujoco_plant.h): repeatable to the bit, the shipped MJCF
// polar robot against the built-in polar_robot plant (independent equations of motion,
// integrated by odeint's Dormand-Prince), and the message of each bad model or scenario.
#include "dlc/plants/mujoco/mujoco_plant.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "dlc/plants/plant.h"
#include "dlc/scenario/scenario.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

using ::testing::HasSubstr;
using test::CurrentTestName;
using test::FreshDir;

const std::string kScenarios = std::string(DLC_SOURCE_DIR) + "/scenarios/";
const std::string kMujocoRobot = kScenarios + "mujoco_polar_robot.yaml";
const std::string kBuiltinRobot = kScenarios + "example2.yaml";

// A learning input that exercises both joints, different at every sample (N, N m).
Eigen::VectorXd InputAt(int k) {
  return Eigen::Vector2d(40.0 * std::sin(0.7 * k + 0.3), 15.0 * std::cos(1.3 * k));
}

// Measurements after each of the maneuver's samples, from the initial state.
std::vector<JointMeasurement> RunOnce(Plant& plant) {
  plant.Reset();
  std::vector<JointMeasurement> all = plant.Measure();
  for (int k = 0; k < plant.steps(); ++k) {
    plant.Step(InputAt(k));
    for (const JointMeasurement& m : plant.Measure()) all.push_back(m);
  }
  return all;
}

TEST(MujocoPlantTest, TheShippedModelStepsItsJointsInAxisOrder) {
  const std::unique_ptr<Plant> plant = MakePlant(LoadScenario(kMujocoRobot));
  const auto& mujoco = dynamic_cast<const MujocoPlant&>(*plant);
  EXPECT_EQ(mujoco.num_axes(), 2);
  EXPECT_TRUE(mujoco.has_velocity());
  EXPECT_EQ(mujoco.timestep(), 0.001);
  EXPECT_EQ(mujoco.substeps(), 100);  // T = 0.1 s
  EXPECT_EQ(mujoco.steps(), 10);
  // Starts on the trajectory: r*(0) = 0.4 m, θ*(0) = 0 (the model's qpos order is θ, r).
  const std::vector<JointMeasurement> start = plant->Measure();
  EXPECT_EQ(start[0].position, 0.4);
  EXPECT_EQ(start[1].position, 0.0);
}

TEST(MujocoPlantTest, RepetitionsAndSeparatePlantsGiveTheSameBytes) {
  const Scenario scenario = LoadScenario(kMujocoRobot);
  const std::unique_ptr<Plant> first = MakePlant(scenario);
  const std::vector<JointMeasurement> a = RunOnce(*first);
  const std::vector<JointMeasurement> b = RunOnce(*first);  // after Reset()
  const std::vector<JointMeasurement> c = RunOnce(*MakePlant(scenario));
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(JointMeasurement)), 0);
  EXPECT_EQ(std::memcmp(a.data(), c.data(), a.size() * sizeof(JointMeasurement)), 0);
  // And the run moved: a plant that ignored the input would also repeat.
  EXPECT_NE(a.back().position, a[1].position);
}

// The MJCF polar robot against the built-in polar_robot plant (eqs. 31-32 integrated by
// adaptive Dormand-Prince at 1e-11): the same inputs, one repetition, positions and velocities.
// Measured: max |Δ| / max |y| over the repetition is 6.5e-11 at most (the velocity of r; the
// positions 9e-12 and 3e-12): MuJoCo's fixed-step RK4 at 1 ms against the adaptive integrator,
// the two integrators' truncation errors, the same equations (the model's 2e-6 kg m² of
// point-mass inertia is taken off the arm's). The bound is 1e-6.
TEST(MujocoPlantTest, TheMjcfPolarRobotAgreesWithTheBuiltInPlant) {
  const std::unique_ptr<Plant> mujoco = MakePlant(LoadScenario(kMujocoRobot));
  const std::unique_ptr<Plant> builtin = MakePlant(LoadScenario(kBuiltinRobot));
  ASSERT_EQ(mujoco->steps(), builtin->steps());
  const std::vector<JointMeasurement> got = RunOnce(*mujoco);
  const std::vector<JointMeasurement> want = RunOnce(*builtin);
  ASSERT_EQ(got.size(), want.size());
  for (int axis = 0; axis < 2; ++axis) {
    double position_scale = 0, velocity_scale = 0, position_error = 0, velocity_error = 0;
    for (size_t i = axis; i < got.size(); i += 2) {
      position_scale = std::max(position_scale, std::abs(want[i].position));
      velocity_scale = std::max(velocity_scale, std::abs(want[i].velocity));
      position_error = std::max(position_error, std::abs(got[i].position - want[i].position));
      velocity_error = std::max(velocity_error, std::abs(got[i].velocity - want[i].velocity));
    }
    const double position_relative = position_error / position_scale;
    const double velocity_relative = velocity_error / velocity_scale;
    std::cout << "axis " << axis << ": max|Δ position|/max|position| = " << position_relative
              << ", max|Δ velocity|/max|velocity| = " << velocity_relative << "\n";
    EXPECT_LT(position_relative, 1e-9) << "axis " << axis;
    EXPECT_LT(velocity_relative, 1e-9) << "axis " << axis;
  }
}

// The linearization by finite differences of MuJoCo samples along x*(t), u*(t) against the
// built-in plant's exact discretization of its analytic linearization (PolarRobotDynamics::
// Linearization), sample by sample, in the same state [r, ṙ, θ, θ̇] (the axes' joints grouped
// in axis order, whatever the model's joint order, here θ then r). Measured: max over k of
// |A_mujoco(k) − A(k)| / |A(k)| is 6e-9, of B 2e-7, C·B(0) agrees to 7e-7 (the finite
// differences' steps of 1e-6 and the rounding they amplify).
TEST(MujocoPlantTest, TheLinearizationAgreesWithTheBuiltInOne) {
  const std::unique_ptr<Plant> mujoco = MakePlant(LoadScenario(kMujocoRobot));
  const std::unique_ptr<Plant> builtin = MakePlant(LoadScenario(kBuiltinRobot));
  for (OutputKind output : {OutputKind::kPosition, OutputKind::kVelocity}) {
    const SampledLinearModel got = mujoco->Linearize(output);
    const SampledLinearModel want = builtin->Linearize(output);
    ASSERT_EQ(got.steps(), want.steps());
    ASSERT_EQ(got.num_states(), 4);
    EXPECT_EQ(got.C, want.C);
    double a_relative = 0, b_relative = 0;
    for (int k = 0; k < got.steps(); ++k) {
      a_relative = std::max(a_relative, (got.A[k] - want.A[k]).norm() /
                                            want.A[k].norm());
      b_relative = std::max(b_relative, (got.B[k] - want.B[k]).norm() / want.B[k].norm());
    }
    const Eigen::MatrixXd first = mujoco->FirstStepInfluence(output);
    const Eigen::MatrixXd first_want = builtin->FirstStepInfluence(output);
    const double first_relative = (first - first_want).norm() / first_want.norm();
    std::cout << "max_k relative difference: A " << a_relative << ", B " << b_relative
              << "; C B(0) " << first_relative << "\n";
    EXPECT_LT(a_relative, 1e-5);
    EXPECT_LT(b_relative, 1e-5);
    EXPECT_LT(first_relative, 1e-5);
  }
}

// --- model files of the test's own: bad input, URDF, a closed form ------------------------

class MujocoModelFileTest : public ::testing::Test {
 protected:
  MujocoModelFileTest() : dir_(CurrentTestName()) {}

  // The error of building the shipped scenario's plant with model file `model` (written into
  // the test's folder when `xml` is not empty) and the `overrides`.
  std::string ErrorOf(const std::string& model, const std::string& xml,
                      std::vector<std::string> overrides = {}) {
    if (!xml.empty()) std::ofstream(dir_ / model) << xml;
    overrides.push_back("plant.model=" + (dir_ / model).string());
    try {
      MakePlant(LoadScenario(kMujocoRobot, overrides));
    } catch (const ScenarioError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error";
    return "";
  }

  FreshDir dir_;
};

// One slide and one hinge (or `second` for the second joint), RK4 at `timestep`.
std::string TwoJointModel(const std::string& second = "<joint name=\"theta\" type=\"hinge\"/>",
                          const std::string& timestep = "0.001") {
  return "<mujoco><option timestep=\"" + timestep + "\" integrator=\"RK4\" gravity=\"0 0 0\"/>"
         "<worldbody><body name=\"a\">" + second +
         "<geom size=\"0.1\" mass=\"1\"/><body name=\"b\"><joint name=\"r\" type=\"slide\"/>"
         "<geom size=\"0.1\" mass=\"1\"/></body></body></worldbody></mujoco>";
}

TEST_F(MujocoModelFileTest, AMissingModelFileIsNamedWithMujocosMessage) {
  const std::string error = ErrorOf("nowhere.xml", "");
  EXPECT_THAT(error, HasSubstr("mujoco_polar_robot.yaml: plant.model: MuJoCo cannot load "));
  EXPECT_THAT(error, HasSubstr((dir_ / "nowhere.xml").string()));
  std::cout << error << "\n";
}

TEST_F(MujocoModelFileTest, AMalformedModelIsNamedWithMujocosMessage) {
  const std::string error = ErrorOf("broken.xml", "<mujoco><worldbody><body name=\"a\">");
  EXPECT_THAT(error,
              HasSubstr("plant.model: MuJoCo cannot load " + (dir_ / "broken.xml").string()));
  EXPECT_THAT(error, HasSubstr("XML"));  // MuJoCo's own words follow
  std::cout << error << "\n";
}

TEST_F(MujocoModelFileTest, AnUnknownJointIsNamedWithTheModelsJoints) {
  EXPECT_THAT(ErrorOf("arm.xml", TwoJointModel(), {"plant.joints=[r, phi]"}),
              HasSubstr("plant.joints.1: " + (dir_ / "arm.xml").string() +
                        " has no joint 'phi'; its joints are theta, r"));
}

TEST_F(MujocoModelFileTest, BallAndFreeJointsAreRefused) {
  EXPECT_THAT(ErrorOf("ball.xml", TwoJointModel("<joint name=\"theta\" type=\"ball\"/>")),
              HasSubstr("plant.joints.1: 'theta' is a ball joint (3 degrees of freedom); an axis "
                        "drives one hinge or slide joint"));
  EXPECT_THAT(ErrorOf("free.xml", TwoJointModel("<freejoint name=\"theta\"/>")),
              HasSubstr("plant.joints.1: 'theta' is a free joint (6 degrees of freedom)"));
}

TEST_F(MujocoModelFileTest, ATimestepThatDoesNotDivideTIsRefusedWithBoth) {
  EXPECT_THAT(ErrorOf("coarse.xml", TwoJointModel("<joint name=\"theta\" type=\"hinge\"/>", "0.003")),
              HasSubstr("sample_time: 0.1 s is not a whole multiple of the timestep 0.003 s of " +
                        (dir_ / "coarse.xml").string()));
}

TEST_F(MujocoModelFileTest, AnUnknownKeyframeAndAWrongQposAreNamed) {
  EXPECT_THAT(ErrorOf("arm.xml", TwoJointModel(), {"plant.keyframe=home"}),
              HasSubstr("plant.keyframe: " + (dir_ / "arm.xml").string() +
                        " has no keyframe 'home'; it has no named one"));
  EXPECT_THAT(ErrorOf("arm.xml", TwoJointModel(), {"plant.qpos=[1, 2, 3]"}),
              HasSubstr("plant.qpos: has 3 values but " + (dir_ / "arm.xml").string() +
                        " has qpos of size 2"));
}

TEST_F(MujocoModelFileTest, AKeyframeSetsTheInitialState) {
  const std::string xml = TwoJointModel();
  const std::string keyed = xml.substr(0, xml.size() - std::string("</mujoco>").size()) +
                            "<keyframe><key name=\"home\" qpos=\"0.25 0.5\" qvel=\"0 0.1\"/>"
                            "</keyframe></mujoco>";
  std::ofstream(dir_ / "keyed.xml") << keyed;
  const std::unique_ptr<Plant> plant = MakePlant(LoadScenario(
      kMujocoRobot, {"plant.model=" + (dir_ / "keyed.xml").string(), "plant.keyframe=home"}));
  const std::vector<JointMeasurement> start = plant->Measure();
  EXPECT_EQ(start[0].position, 0.5);   // r
  EXPECT_EQ(start[0].velocity, 0.1);
  EXPECT_EQ(start[1].position, 0.25);  // theta
}

// A servo too stiff for the timestep makes RK4 diverge: MuJoCo's warning stops the step with a
// PlantFailure naming the time and the joint (r is the model's second degree of freedom, so a
// joint found from MuJoCo's index is not the first one by default).
TEST(MujocoPlantTest, AnUnstableSimulationIsAPlantFailureNamingTheJoint) {
  const std::unique_ptr<Plant> plant =
      MakePlant(LoadScenario(kMujocoRobot, {"plant.kp=[1e9, 450.9]"}));
  try {
    for (int k = 0; k < plant->steps(); ++k) plant->Step(Eigen::Vector2d::Zero());
    FAIL() << "no failure";
  } catch (const PlantFailure& e) {
    EXPECT_THAT(e.what(), HasSubstr("the MuJoCo simulation went unstable at t = "));
    EXPECT_THAT(e.what(), HasSubstr(" s, joint 'r': MuJoCo warning: Nan, Inf or huge value in "));
    EXPECT_THAT(e.what(), HasSubstr("; lower the gains or the model's timestep"));
    std::cout << e.what() << "\n";
  }
  // Reset() makes the plant usable again: its first sample is the same as before.
  plant->Reset();
  EXPECT_EQ(plant->Measure()[0].position, 0.4);
}

// The finite-difference linearization against a closed form: one hinge of inertia I = 0.5
// kg m² about its axis with the servo, I q̈ = −kp (q − q*) − kd (q̇ − q̇*) + u, is linear, so
// its sampled model is exactly A = e^{A_c T}, B = ∫_0^T e^{A_c s} ds B_c (one matrix
// exponential of the augmented [A_c B_c; 0 0]), the same at every sample. Measured: A agrees
// to 4e-10 relative, B to 5e-9 (RK4 at 1 ms, central differences of 1e-6).
TEST_F(MujocoModelFileTest, TheLinearizationOfOneHingeIsItsExactDiscretization) {
  std::ofstream(dir_ / "hinge.xml")
      << "<mujoco><compiler inertiafromgeom=\"false\"/>"
         "<option timestep=\"0.001\" integrator=\"RK4\" gravity=\"0 0 0\"/><worldbody>"
         "<body name=\"link\"><joint name=\"q\" type=\"hinge\" axis=\"0 0 1\"/>"
         "<inertial pos=\"0 0 0\" mass=\"1\" diaginertia=\"0.3 0.3 0.5\"/></body>"
         "</worldbody></mujoco>";
  const double inertia = 0.5, kp = 20.0, kd = 3.0, T = 0.1;
  const std::unique_ptr<Plant> plant = MakePlant(LoadScenario(
      kMujocoRobot, {"plant.model=" + (dir_ / "hinge.xml").string(), "plant.joints=[q]",
                     "plant.kp=[20]", "plant.kd=[3]", "plant.units=[rad]",
                     "axes=[{trajectory: s2}]"}));
  Eigen::Matrix3d augmented = Eigen::Matrix3d::Zero();
  augmented.block<2, 2>(0, 0) << 0.0, 1.0, -kp / inertia, -kd / inertia;
  augmented(1, 2) = 1.0 / inertia;
  const Eigen::Matrix3d exact = (augmented * T).exp();
  const Eigen::Matrix2d A = exact.block<2, 2>(0, 0);
  const Eigen::Vector2d B = exact.block<2, 1>(0, 2);
  const SampledLinearModel model = plant->Linearize(OutputKind::kPosition);
  ASSERT_EQ(model.steps(), 10);
  double a_relative = 0, b_relative = 0;
  for (int k = 0; k < model.steps(); ++k) {
    a_relative = std::max(a_relative, (model.A[k] - A).norm() / A.norm());
    b_relative = std::max(b_relative, (model.B[k] - B).norm() / B.norm());
  }
  std::cout << "one hinge: max_k relative difference A " << a_relative << ", B " << b_relative
            << "\n";
  EXPECT_LT(a_relative, 1e-6);
  EXPECT_LT(b_relative, 1e-6);
  EXPECT_EQ(model.C, (Eigen::MatrixXd(1, 2) << 1.0, 0.0).finished());
}

// URDF, which mj_loadXML reads too: a revolute joint is a hinge, a prismatic one a slide.
TEST_F(MujocoModelFileTest, AUrdfModelIsSteppedLikeAnMjcfOne) {
  const std::string urdf =
      "<robot name=\"arm\">"
      "<link name=\"base\"/>"
      "<link name=\"arm\"><inertial><mass value=\"2\"/>"
      "<inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
      "<link name=\"carriage\"><inertial><mass value=\"1\"/>"
      "<inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
      "<joint name=\"theta\" type=\"continuous\"><parent link=\"base\"/><child link=\"arm\"/>"
      "<axis xyz=\"0 0 1\"/></joint>"
      "<joint name=\"r\" type=\"prismatic\"><parent link=\"arm\"/><child link=\"carriage\"/>"
      "<axis xyz=\"1 0 0\"/><limit lower=\"-10\" upper=\"10\" effort=\"100\" velocity=\"10\"/></joint>"
      "</robot>";
  std::ofstream(dir_ / "arm.urdf") << urdf;
  const std::unique_ptr<Plant> plant =
      MakePlant(LoadScenario(kMujocoRobot, {"plant.model=" + (dir_ / "arm.urdf").string()}));
  const auto& mujoco = dynamic_cast<const MujocoPlant&>(*plant);
  EXPECT_EQ(mujoco.timestep(), 0.002);  // MuJoCo's default: a URDF sets none
  EXPECT_EQ(mujoco.substeps(), 50);
  const std::vector<JointMeasurement> a = RunOnce(*plant);
  const std::vector<JointMeasurement> b = RunOnce(*plant);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(JointMeasurement)), 0);
  EXPECT_EQ(a[0].position, 0.4);                   // r starts on r*(0)
  EXPECT_NE(a.back().position, a[0].position);     // and moves
}

}  // namespace
}  // namespace dlc
