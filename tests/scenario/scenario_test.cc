// Scenario files: the shipped examples carry the spec's defaults, every --set key works, and every
// bad input ends in one ScenarioError line that names the key.
#include "dlc/scenario/scenario.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/test_support.h"

namespace dlc {
namespace {

namespace fs = std::filesystem;

const std::string kExample1 = std::string(DLC_SOURCE_DIR) + "/scenarios/example1.yaml";
const std::string kExample2 = std::string(DLC_SOURCE_DIR) + "/scenarios/example2.yaml";

/// The text of the ScenarioError that loading throws, or "" (and a test failure) if it loads.
std::string ErrorOf(const std::string& path, const std::vector<std::string>& overrides = {}) {
  try {
    LoadScenario(path, overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected a ScenarioError, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << path << " loaded without error";
  return "";
}

/// A ScenarioError message is one line, starts with the file, names the key, and contains
/// every fragment given.
void ExpectError(const std::string& message, const std::string& path, const std::string& key,
                 const std::vector<std::string>& fragments = {}) {
  EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
  EXPECT_EQ(message.rfind(path + ":", 0), 0u) << "does not start with the file: " << message;
  EXPECT_NE(message.find(": " + key), std::string::npos)
      << "does not name " << key << ": " << message;
  for (const std::string& fragment : fragments) {
    EXPECT_NE(message.find(fragment), std::string::npos)
        << "lacks '" << fragment << "': " << message;
  }
}

void ExpectSameTrajectory(const Trajectory& actual, const Trajectory& expected) {
  for (double t : {0.0, 0.1, 0.25, 0.5, 0.7, 0.95, 1.0}) {
    EXPECT_DOUBLE_EQ(actual.Position(t), expected.Position(t)) << "t = " << t;
    EXPECT_DOUBLE_EQ(actual.Velocity(t), expected.Velocity(t)) << "t = " << t;
  }
}

TEST(ScenarioTest, Example1HasTheSpecDefaults) {
  const Scenario s = LoadScenario(kExample1);
  EXPECT_EQ(s.name, "example1");
  EXPECT_EQ(s.source, kExample1);
  EXPECT_EQ(s.repetitions, 51);
  EXPECT_DOUBLE_EQ(s.sample_time, 0.02);
  EXPECT_DOUBLE_EQ(s.duration, 1.0);
  EXPECT_EQ(s.steps(), 50);
  EXPECT_EQ(s.tolerance, 0.0);

  ASSERT_EQ(s.plant.type, PlantSpec::Type::kCoupledLti);
  const CoupledLtiSpec& lti = s.plant.lti;
  ASSERT_EQ(lti.subsystems.size(), 2u);
  const double a[] = {0.905, 0.923}, c[] = {0.099, 0.077};
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(lti.subsystems[i].A, Eigen::MatrixXd::Constant(1, 1, a[i]));
    EXPECT_EQ(lti.subsystems[i].B, Eigen::MatrixXd::Constant(1, 1, 1.0));
    EXPECT_EQ(lti.subsystems[i].C, Eigen::MatrixXd::Constant(1, 1, c[i]));
  }
  EXPECT_EQ(lti.coupling, 0.5);
  Eigen::MatrixXd coupling_matrix(2, 2);
  coupling_matrix << 0, 1, 0, 0;
  EXPECT_EQ(lti.coupling_matrix, coupling_matrix);

  ASSERT_EQ(s.num_axes(), 2);
  ExpectSameTrajectory(s.axes[0].trajectory, Trajectory::Shape("s1"));
  ExpectSameTrajectory(s.axes[1].trajectory, Trajectory::Shape("s2"));
  for (const AxisSpec& axis : s.axes) {
    EXPECT_FALSE(axis.input_influence);  // resolved from the plant, not written in the file
    EXPECT_FALSE(axis.gain);
    EXPECT_FALSE(axis.learning_matrix);
    EXPECT_FALSE(axis.learning_column);
  }

  EXPECT_EQ(s.learning.rule, LearningRule::kAlternating);
  EXPECT_DOUBLE_EQ(s.learning.eigenvalue, 0.66);
  EXPECT_EQ(s.learning.initial_input, InitialInput::kDesired);
  EXPECT_EQ(s.learning.output, OutputKind::kPosition);
  EXPECT_FALSE(s.learning.refuse_unstable);
  EXPECT_EQ(s.plot_repetitions, (std::vector<int>{1, 2, 3, 5, 10, 51}));
}

TEST(ScenarioTest, Example2HasTheSpecDefaults) {
  const Scenario s = LoadScenario(kExample2);
  EXPECT_EQ(s.name, "example2");
  EXPECT_EQ(s.repetitions, 51);
  EXPECT_DOUBLE_EQ(s.sample_time, 0.1);
  EXPECT_EQ(s.steps(), 10);

  ASSERT_EQ(s.plant.type, PlantSpec::Type::kPolarRobot);
  const PolarRobotSpec& robot = s.plant.robot;
  EXPECT_EQ(robot.model, PolarRobotSpec::Model::kNonlinear);
  EXPECT_DOUBLE_EQ(robot.mass_base, 39.28);
  EXPECT_DOUBLE_EQ(robot.mass_load, 10.0);
  EXPECT_DOUBLE_EQ(robot.load_offset, 0.6);
  EXPECT_DOUBLE_EQ(robot.inertia, 1.93);
  EXPECT_DOUBLE_EQ(robot.kp_r, 985.6);
  EXPECT_DOUBLE_EQ(robot.kd_r, 443.5);
  EXPECT_DOUBLE_EQ(robot.kp_theta, 450.9);
  EXPECT_DOUBLE_EQ(robot.kd_theta, 182.2);
  EXPECT_DOUBLE_EQ(robot.integration_tolerance, 1e-11);

  ASSERT_EQ(s.num_axes(), 2);
  ExpectSameTrajectory(s.axes[0].trajectory, Trajectory::Shape("s1", 0.4));  // r* = 0.4 + s1
  ExpectSameTrajectory(s.axes[1].trajectory, Trajectory::Shape("s2"));       // θ* = s2
  EXPECT_DOUBLE_EQ(s.axes[0].trajectory.Position(0.0), 0.4);

  EXPECT_EQ(s.learning.rule, LearningRule::kAlternating);
  EXPECT_DOUBLE_EQ(s.learning.eigenvalue, 0.66);
  EXPECT_EQ(s.learning.initial_input, InitialInput::kZero);
  EXPECT_EQ(s.learning.output, OutputKind::kPosition);
  EXPECT_EQ(s.plot_repetitions, (std::vector<int>{1, 2, 3, 5, 10, 51}));
}

TEST(ScenarioTest, LearningRuleNamesRoundTrip) {
  for (LearningRule rule : {LearningRule::kIntegral, LearningRule::kAlternating,
                            LearningRule::kAlternatingEigenvalue, LearningRule::kMatrix}) {
    EXPECT_EQ(ParseLearningRule(ToString(rule)), rule);
  }
  EXPECT_EQ(ToString(LearningRule::kAlternatingEigenvalue), "alternating_eigenvalue");
  EXPECT_THROW(ParseLearningRule("alternate"), std::invalid_argument);
}

// ------------------------------------------------------------------------------------------
// --set

TEST(ScenarioOverrideTest, TheIssueKeysOverrideTheFile) {
  Scenario s = LoadScenario(
      kExample1, {"repetitions=5", "sample_time=0.01", "plant.coupling=5", "learning.rule=integral",
                  "learning.eigenvalue=0.5", "learning.initial_input=zero"});
  EXPECT_EQ(s.repetitions, 5);
  EXPECT_DOUBLE_EQ(s.sample_time, 0.01);
  EXPECT_EQ(s.steps(), 100);
  EXPECT_EQ(s.plant.lti.coupling, 5.0);
  EXPECT_EQ(s.learning.rule, LearningRule::kIntegral);
  EXPECT_DOUBLE_EQ(s.learning.eigenvalue, 0.5);
  EXPECT_EQ(s.learning.initial_input, InitialInput::kZero);
  // `last` follows the repetitions, and plot repetitions beyond them are skipped.
  EXPECT_EQ(s.plot_repetitions, (std::vector<int>{1, 2, 3, 5}));

  s = LoadScenario(kExample2, {"plant.model=linearized", "learning.output=velocity",
                               "learning.rule=alternating_eigenvalue", "sample_time=0.05",
                               "learning.initial_input=desired"});
  EXPECT_EQ(s.plant.robot.model, PolarRobotSpec::Model::kLinearized);
  EXPECT_EQ(s.learning.output, OutputKind::kVelocity);
  EXPECT_EQ(s.learning.rule, LearningRule::kAlternatingEigenvalue);
  EXPECT_EQ(s.learning.initial_input, InitialInput::kDesired);
  EXPECT_EQ(s.steps(), 20);
}

TEST(ScenarioOverrideTest, LaterOverridesWinAndValuesAreYaml) {
  const Scenario s = LoadScenario(
      kExample1, {"plant.coupling=1", "plant.coupling=0.25", "plots.repetitions=[1, 2, 51]",
                  "plant.coupling_matrix=[[0, 0], [1, 0]]", "plant.subsystems.1.A=0.5",
                  "learning.refuse_unstable=true", "name=custom"});
  EXPECT_EQ(s.plant.lti.coupling, 0.25);
  EXPECT_EQ(s.plot_repetitions, (std::vector<int>{1, 2, 51}));
  EXPECT_EQ(s.plant.lti.coupling_matrix(1, 0), 1.0);
  EXPECT_EQ(s.plant.lti.coupling_matrix(0, 1), 0.0);
  EXPECT_EQ(s.plant.lti.subsystems[1].A(0, 0), 0.5);
  EXPECT_TRUE(s.learning.refuse_unstable);
  EXPECT_EQ(s.name, "custom");
}

TEST(ScenarioOverrideTest, KnownKeysMissingFromTheFileCanBeAdded) {
  const Scenario s = LoadScenario(kExample1, {"axes.0.gain=3", "axes.1.input_influence=0.08",
                                              "axes.1.scale=2", "axes.1.offset=-1"});
  EXPECT_EQ(s.axes[0].gain, 3.0);
  EXPECT_FALSE(s.axes[1].gain);
  EXPECT_EQ(s.axes[1].input_influence, 0.08);
  ExpectSameTrajectory(s.axes[1].trajectory, Trajectory::Shape("s2", -1.0, 2.0));
}

TEST(ScenarioOverrideTest, InputInfluenceIdentifyAndItsProbe) {
  const Scenario s = LoadScenario(kExample1, {"axes.1.input_influence=identify",
                                              "axes.1.probe=0.25"});
  EXPECT_FALSE(s.axes[0].identify_input_influence);
  EXPECT_FALSE(s.axes[0].probe);
  EXPECT_TRUE(s.axes[1].identify_input_influence);
  EXPECT_FALSE(s.axes[1].input_influence);
  EXPECT_EQ(s.axes[1].probe, 0.25);
}

TEST(ScenarioOverrideTest, MatrixRuleTakesAColumnOrAMatrixOfSizeP) {
  // p = 5 with sample_time 0.2: a Toeplitz first column for axis 0, a full matrix for axis 1.
  const std::string matrix = "[[1,0,0,0,0],[2,1,0,0,0],[0,2,1,0,0],[0,0,2,1,0],[0,0,0,2,1]]";
  const Scenario s = LoadScenario(
      kExample1, {"sample_time=0.2", "learning.rule=matrix",
                  "axes.0.learning_column=[3, -3, 3, -3, 3]", "axes.1.learning_matrix=" + matrix});
  EXPECT_EQ(s.learning.rule, LearningRule::kMatrix);
  ASSERT_TRUE(s.axes[0].learning_column);
  EXPECT_EQ(*s.axes[0].learning_column, (Eigen::VectorXd(5) << 3, -3, 3, -3, 3).finished());
  ASSERT_TRUE(s.axes[1].learning_matrix);
  EXPECT_EQ(s.axes[1].learning_matrix->rows(), 5);
  EXPECT_EQ((*s.axes[1].learning_matrix)(3, 2), 2.0);
  EXPECT_EQ((*s.axes[1].learning_matrix)(3, 3), 1.0);
}

TEST(ScenarioOverrideTest, BadOverridesNameTheKey) {
  ExpectError(ErrorOf(kExample1, {"plant.couplng=5"}), kExample1, "plant.couplng",
              {"unknown key", "known keys here: type, subsystems, coupling, coupling_matrix"});
  ExpectError(ErrorOf(kExample1, {"axes.0.gian=3"}), kExample1, "axes.0.gian",
              {"unknown key", "gain"});
  ExpectError(ErrorOf(kExample1, {"repetitions"}), kExample1, "--set repetitions", {"key=value"});
  ExpectError(ErrorOf(kExample1, {"axes.x.gain=3"}), kExample1, "axes.x.gain", {"not an index"});
  ExpectError(ErrorOf(kExample1, {"axes.7.gain=3"}), kExample1, "axes.7.gain",
              {"out of range", "2 items"});
  ExpectError(ErrorOf(kExample1, {"repetitions.x=3"}), kExample1, "repetitions.x",
              {"single value"});
  ExpectError(ErrorOf(kExample1, {"plots.repetitions=[1, 2"}), kExample1, "plots.repetitions",
              {"not valid YAML"});
  ExpectError(ErrorOf(kExample1, {"plant..coupling=1"}), kExample1, "plant..coupling",
              {"empty key"});
  // A robot key on the LTI plant: known to the schema, but not for this plant type.
  ExpectError(ErrorOf(kExample1, {"plant.model=linearized"}), kExample1, "plant.model",
              {"unknown key", "coupling_matrix"});
  // Appending a third axis to a two-subsystem plant.
  ExpectError(ErrorOf(kExample1, {"axes.2.trajectory=s1"}), kExample1, "axes",
              {"3 items", "2 subsystems"});
}

// ------------------------------------------------------------------------------------------
// Validation

TEST(ScenarioValidationTest, WrongTypesAndRangesNameTheKeyAndTheFix) {
  struct Case {
    std::vector<std::string> overrides;
    std::string key;
    std::vector<std::string> fragments;
  };
  const std::vector<Case> cases = {
      {{"repetitions=abc"}, "repetitions", {"expected an integer, got 'abc'"}},
      {{"repetitions=2.5"}, "repetitions", {"expected an integer"}},
      {{"repetitions=0"}, "repetitions", {">= 1"}},
      {{"sample_time=-0.1"}, "sample_time", {"must be > 0", "-0.1"}},
      {{"sample_time=fast"}, "sample_time", {"expected a number, got 'fast'"}},
      {{"sample_time=0.03"}, "sample_time", {"whole number", "duration / p"}},
      {{"duration=0"}, "duration", {"must be > 0"}},
      {{"tolerance=-1"}, "tolerance", {">= 0"}},
      {{"learning.eigenvalue=.nan"}, "learning.eigenvalue", {"finite"}},
      {{"learning.eigenvalue=.inf"}, "learning.eigenvalue", {"finite"}},
      {{"learning.eigenvalue=[0.5]"}, "learning.eigenvalue", {"got a list"}},
      {{"learning.rule=alternate"},
       "learning.rule",
       {"'alternate'", "integral, alternating, alternating_eigenvalue, matrix"}},
      {{"learning.initial_input=ones"}, "learning.initial_input", {"zero, desired"}},
      {{"learning.output=acceleration"}, "learning.output", {"position, velocity"}},
      {{"learning.output=velocity"}, "learning.output", {"polar_robot", "output=position"}},
      {{"learning.refuse_unstable=maybe"}, "learning.refuse_unstable", {"true or false"}},
      {{"plant.type=scara"}, "plant.type", {"coupled_lti, polar_robot"}},
      {{"plant.coupling=strong"}, "plant.coupling", {"expected a number"}},
      {{"plant.coupling_matrix=[[0, 1]]"}, "plant.coupling_matrix", {"2x2", "1x2"}},
      {{"plant.coupling_matrix=[[0, 1], [0]]"}, "plant.coupling_matrix.1",
       {"row 1 has 1 number, expected 2 (the total state dimension)"}},
      {{"plant.subsystems.0.A=[[1, 2]]"}, "plant.subsystems.0.A", {"square"}},
      {{"plant.subsystems.0.B=[[1], [2]]"}, "plant.subsystems.0.B", {"1x1"}},
      {{"plant.subsystems.0.C=[[1], [2]]"}, "plant.subsystems.0.C", {"1x1"}},
      {{"plant.subsystems.0.D=1"}, "plant.subsystems.0.D", {"unknown key", "A, B, C"}},
      {{"plant.subsystems=[]"}, "plant.subsystems", {"non-empty list"}},
      {{"axes.0.trajectory=s3"}, "axes.0.trajectory", {"'s3'", "s1, s2"}},
      {{"axes.0.trajectory_csv=x.csv"}, "axes.0", {"not both"}},
      {{"axes.0.input_influence=0"}, "axes.0.input_influence", {"non-zero"}},
      {{"axes.0.input_influence=idenfity"},
       "axes.0.input_influence",
       {"expected a finite non-zero number or identify, got 'idenfity'"}},
      {{"axes.0.input_influence=[identify]"}, "axes.0.input_influence", {"or identify"}},
      {{"axes.0.input_influence=identify", "learning.rule=matrix",
        "axes.0.learning_column=[1]", "axes.1.learning_column=[1]", "sample_time=1"},
       "axes.0.input_influence",
       {"learning.rule matrix derives none", "integral, alternating, alternating_eigenvalue"}},
      {{"axes.0.input_influence=identify", "axes.0.gain=3"},
       "axes.0.input_influence",
       {"axes.0.gain gives the gain; drop one"}},
      {{"axes.0.probe=0.1"}, "axes.0.probe", {"set axes.0.input_influence=identify or drop it"}},
      {{"axes.0.input_influence=identify", "axes.0.probe=0"}, "axes.0.probe", {"non-zero"}},
      {{"axes.0.input_influence=identify", "axes.0.probe=.inf"}, "axes.0.probe", {"finite"}},
      {{"axes.0.input_influence=identify", "axes.0.probe=small"},
       "axes.0.probe",
       {"expected a number, got 'small'"}},
      {{"axes.0.gain=big"}, "axes.0.gain", {"expected a number"}},
      {{"learning.rule=matrix"}, "axes.0", {"learning_matrix", "learning_column"}},
      {{"learning.rule=matrix", "sample_time=0.5", "axes.0.learning_column=[1]",
        "axes.1.learning_column=[1, 1]"},
       "axes.0.learning_column",
       {"2 numbers", "got 1"}},
      {{"learning.rule=matrix", "sample_time=0.5", "axes.0.learning_column=[1, 1]",
        "axes.1.learning_matrix=[[1, 0.5], [1, 1]]"},
       "axes.1.learning_matrix",
       {"lower-triangular", "(0, 1)"}},
      {{"learning.rule=matrix", "sample_time=0.5", "axes.0.learning_column=[1, 1]",
        "axes.1.learning_matrix=[[1]]"},
       "axes.1.learning_matrix",
       {"2x2", "1x1"}},
      {{"plots.repetitions=[1, 0]"}, "plots.repetitions.1", {"count from 1", "last"}},
      {{"plots.repetitions=[1, first]"}, "plots.repetitions.1", {"expected an integer"}},
      {{"plots.repetitions=3"}, "plots.repetitions", {"list"}},
      {{"plots.colour=red"}, "plots.colour", {"unknown key", "repetitions"}},
      {{"learning=fast"}, "learning", {"expected a map"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.overrides.back());
    ExpectError(ErrorOf(kExample1, c.overrides), kExample1, c.key, c.fragments);
  }
}

TEST(ScenarioValidationTest, PlotsAreSvgUnlessPngIsAsked) {
  EXPECT_EQ(LoadScenario(kExample1).plot_format, PlotFormat::kSvg);
  EXPECT_EQ(LoadScenario(kExample1, {"plots.format=png"}).plot_format, PlotFormat::kPng);
  ExpectError(ErrorOf(kExample1, {"plots.format=jpeg"}), kExample1, "plots.format",
              {"svg, png"});
}

TEST(ScenarioValidationTest, TheProtocolSectionDefaultsToLockStepAndIsChecked) {
  const Scenario plain = LoadScenario(kExample1);
  EXPECT_EQ(plain.protocol.mode, ProtocolMode::kLockstep);
  EXPECT_FALSE(plain.protocol.clocked());
  const Scenario realtime = LoadScenario(kExample1, {"protocol.mode=realtime", "protocol.time_scale=0.1"});
  EXPECT_EQ(realtime.protocol.mode, ProtocolMode::kRealtime);
  EXPECT_EQ(realtime.protocol.time_scale, 0.1);
  EXPECT_TRUE(realtime.protocol.clocked());
  const Scenario fast_batch = LoadScenario(kExample1, {"protocol.mode=batch", "protocol.time_scale=0"});
  EXPECT_FALSE(fast_batch.protocol.clocked()) << "batch with time_scale 0 plays at once";
  ExpectError(ErrorOf(kExample1, {"protocol.mode=realtim"}), kExample1, "protocol.mode",
              {"lockstep, realtime, batch"});
  ExpectError(ErrorOf(kExample1, {"protocol.time_scale=-1"}), kExample1, "protocol.time_scale",
              {">= 0"});
  ExpectError(ErrorOf(kExample1, {"protocol.mode=realtime", "protocol.time_scale=0"}), kExample1,
              "protocol.time_scale", {"mode=batch"});
  ExpectError(ErrorOf(kExample1, {"protocol.speed=2"}), kExample1, "protocol.speed",
              {"mode, time_scale"});
}

TEST(ScenarioValidationTest, RobotRangesNameTheKey) {
  ExpectError(ErrorOf(kExample2, {"plant.model=rigid"}), kExample2, "plant.model",
              {"nonlinear, linearized"});
  ExpectError(ErrorOf(kExample2, {"plant.mass_base=-1"}), kExample2, "plant.mass_base", {"> 0"});
  ExpectError(ErrorOf(kExample2, {"plant.inertia=0"}), kExample2, "plant.inertia", {"> 0"});
  ExpectError(ErrorOf(kExample2, {"plant.integration_tolerance=0.1"}), kExample2,
              "plant.integration_tolerance", {"1e-3"});
  ExpectError(ErrorOf(kExample2, {"plant.coupling=5"}), kExample2, "plant.coupling",
              {"unknown key", "known keys here: type, model, mass_base"});
  ExpectError(ErrorOf(kExample2, {"axes.2.trajectory=s1"}), kExample2, "axes",
              {"3 items", "2 joints"});
}

// ------------------------------------------------------------------------------------------
// Scenario files written by the test: strictness of the file itself, CSV trajectories.

class ScenarioFileTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    fs::create_directories(fs::path(path).parent_path());
    std::ofstream(path) << text;
    return path;
  }
  /// Example 1's file with each `from` replaced by its `to` (each must occur).
  std::string Example1With(const std::vector<std::pair<std::string, std::string>>& edits) {
    std::ifstream in(kExample1);
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    for (const auto& [from, to] : edits) {
      const size_t at = yaml.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      if (at != std::string::npos) yaml.replace(at, from.size(), to);
    }
    return Write("edited.yaml", yaml);
  }
  std::string Example1With(const std::string& from, const std::string& to) {
    return Example1With({{from, to}});
  }

  const test::FreshDir dir_{test::CurrentTestName()};
};

TEST_F(ScenarioFileTest, UnknownKeysAnywhereAreRejectedWithTheKnownOnes) {
  std::string path = Example1With("  coupling: 0.5", "  couplng: 0.5");
  ExpectError(ErrorOf(path), path, "plant.couplng",
              {"unknown key", "known keys here: type, subsystems, coupling, coupling_matrix"});
  path = Example1With("repetitions: 51", "repetition: 51");
  ExpectError(ErrorOf(path), path, "repetition", {"unknown key", "repetitions"});
  path = Example1With("{trajectory: s2}", "{trajectory: s2, gian: 1}");
  ExpectError(ErrorOf(path), path, "axes.1.gian", {"unknown key", "gain"});
  path = Example1With("  eigenvalue: 0.66", "  eigenvalue: 0.66\n  eigenvalue: 0.5");
  ExpectError(ErrorOf(path), path, "learning.eigenvalue", {"twice"});
  path = Example1With("  coupling: 0.5", "  coupling: 0.5  \n  extra: {deep: 1}");
  ExpectError(ErrorOf(path), path, "plant.extra", {"unknown key"});
}

TEST_F(ScenarioFileTest, MissingSectionsAndBrokenFiles) {
  std::string path = Example1With("  type: coupled_lti\n", "");
  ExpectError(ErrorOf(path), path, "plant.type", {"missing"});
  path = Example1With("  coupling_matrix: [[0.0, 1.0], [0.0, 0.0]]", "");
  ExpectError(ErrorOf(path), path, "plant.coupling_matrix", {"missing", "2x2"});
  path = Example1With("axes:\n  - {trajectory: s1}\n  - {trajectory: s2}\n", "");
  ExpectError(ErrorOf(path), path, "axes", {"missing"});
  path = Example1With("  - {trajectory: s1}", "  - {offset: 1}");
  ExpectError(ErrorOf(path), path, "axes.0", {"trajectory", "trajectory_csv"});

  // Without coupling, the coupling matrix may be left out.
  path = Example1With(
      {{"  coupling: 0.5", "  coupling: 0"}, {"  coupling_matrix: [[0.0, 1.0], [0.0, 0.0]]", ""}});
  const Scenario s = LoadScenario(path);
  EXPECT_EQ(s.plant.lti.coupling_matrix, Eigen::MatrixXd::Zero(2, 2));

  path = Write("broken.yaml", "name: x\nplant: [unclosed\n");
  const std::string message = ErrorOf(path);
  EXPECT_EQ(message.rfind(path + ":", 0), 0u) << message;
  EXPECT_NE(message.find("not valid YAML"), std::string::npos) << message;
  EXPECT_TRUE(std::regex_search(message, std::regex(":[0-9]+:[0-9]+: "))) << message;

  path = Write("list.yaml", "- 1\n- 2\n");
  EXPECT_NE(ErrorOf(path).find("YAML map"), std::string::npos);

  const std::string missing = (dir_ / "missing.yaml").string();
  EXPECT_NE(ErrorOf(missing).find(missing + ": cannot open"), std::string::npos);
}

TEST_F(ScenarioFileTest, StateSpaceSubsystemsAndScalarShorthand) {
  // A second-order subsystem given as matrices next to a first-order one given as scalars;
  // B as a flat list is a column, C as a flat list a row.
  const std::string path = Write("three_states.yaml", R"(
plant:
  type: coupled_lti
  subsystems:
    - {A: [[0.9, 0.1], [0.0, 0.8]], B: [0.0, 1.0], C: [1.0, 0.0]}
    - {A: 0.7, B: 2, C: 0.5}
  coupling: 0.1
  coupling_matrix: [[0, 0, 1], [0, 0, 0], [0, 0, 0]]
axes:
  - {trajectory: s1}
  - {trajectory: s2}
)");
  const Scenario s = LoadScenario(path);
  EXPECT_EQ(s.name, "three_states");  // from the file name when absent
  EXPECT_EQ(s.repetitions, 51);       // struct defaults for what the file leaves out
  EXPECT_EQ(s.learning.rule, LearningRule::kAlternating);
  EXPECT_EQ(s.learning.initial_input, InitialInput::kZero);
  EXPECT_EQ(s.plot_repetitions, (std::vector<int>{1, 2, 3, 5, 10, 51}));
  const LtiSubsystem& first = s.plant.lti.subsystems[0];
  EXPECT_EQ(first.B, (Eigen::MatrixXd(2, 1) << 0.0, 1.0).finished());
  EXPECT_EQ(first.C, (Eigen::MatrixXd(1, 2) << 1.0, 0.0).finished());
  EXPECT_EQ(s.plant.lti.subsystems[1].B(0, 0), 2.0);
  EXPECT_EQ(s.plant.lti.coupling_matrix.rows(), 3);

  ExpectError(ErrorOf(path, {"plant.coupling_matrix=[[0, 1], [0, 0]]"}), path,
              "plant.coupling_matrix", {"3x3"});
  ExpectError(ErrorOf(path, {"plant.subsystems.0.A=[0.9, 0.8]"}), path, "plant.subsystems.0.A",
              {"list of rows"});
  ExpectError(ErrorOf(path, {"plant.subsystems.0.B=[1, 2, 3]"}), path, "plant.subsystems.0.B",
              {"2x1", "3x1"});
}

TEST_F(ScenarioFileTest, CsvTrajectoriesAreRelativeToTheScenarioFile) {
  Write("tables/r.csv", "t,position\n0,0.4\n0.5,0.9\n1,0.4\n");
  const std::string path = Write("robot.yaml", R"(
plant: {type: polar_robot}
sample_time: 0.1
axes:
  - {trajectory_csv: tables/r.csv}
  - {trajectory: s2}
)");
  const Scenario s = LoadScenario(path);
  EXPECT_EQ(s.plant.type, PlantSpec::Type::kPolarRobot);
  EXPECT_EQ(s.plant.robot.mass_load, 10.0);  // PolarRobotSpec defaults
  EXPECT_DOUBLE_EQ(s.axes[0].trajectory.Position(0.25), 0.65);
  EXPECT_DOUBLE_EQ(s.axes[0].trajectory.Position(0.75), 0.65);

  ExpectError(ErrorOf(path, {"axes.0.offset=1"}), path, "axes.0.offset", {"shapes only"});
  ExpectError(ErrorOf(path, {"axes.0.trajectory_csv=tables/none.csv"}), path,
              "axes.0.trajectory_csv", {"none.csv", "cannot open"});
  Write("tables/bad.csv", "t,position\n0,0.4\n0.5,oops\n");
  ExpectError(ErrorOf(path, {"axes.0.trajectory_csv=tables/bad.csv"}), path,
              "axes.0.trajectory_csv", {"bad.csv:3:", "oops"});
}

}  // namespace
}  // namespace dlc
