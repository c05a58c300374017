// dlc split's per-process files: what each process reads back is exactly its part of the
// scenario (the learners, p and T, the coordinator's counts bit for bit), the plant's file runs
// the same study, an agent's file holds nothing of the plant, and wrong files are refused with
// one line naming the key and the fix.
#include "dlc/scenario/process_config.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <gtest/gtest.h>

#include "dlc/common/text_format.h"
#include "dlc/learning/axis_learner.h"
#include "dlc/plants/plant.h"
#include "dlc/study/study.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

using test::FreshDir;

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

struct Split {
  Scenario resolved;
  SplitFiles files;
};

Split SplitOf(const std::string& scenario, const std::vector<std::string>& overrides,
              const FreshDir& dir) {
  Split split;
  split.resolved = PrepareStudy(LoadScenario(scenario, overrides), RefuseUnstable::kNever).scenario;
  split.files = WriteSplit(scenario, overrides, split.resolved, dir.string());
  return split;
}

void ExpectSameLearner(const AxisLearner& got, const AxisLearner& want) {
  EXPECT_EQ(got.axis(), want.axis());
  EXPECT_EQ(got.steps(), want.steps());
  EXPECT_EQ(got.desired(), want.desired());       // bit for bit
  EXPECT_EQ(got.memory().input, want.memory().input);
}

// With identify, no model-derived number reaches the agent: its file says identify, its
// configuration holds no C_iB_i (though the scenario resolved one for the analysis), and its
// learner is the identifying learner dlc simulate builds.
TEST(SplitIdentifyTest, TheAgentFileHoldsNoInputInfluence) {
  const FreshDir dir("split_identify");
  const std::string scenario = DLC_SOURCE_DIR "/scenarios/example2.yaml";
  const Split split = SplitOf(scenario, {"axes.0.input_influence=identify", "axes.0.probe=0.5"},
                              dir);
  ASSERT_TRUE(split.resolved.axes[0].input_influence.has_value());  // for the analysis
  const std::string text = Read(split.files.axes[0]);
  EXPECT_NE(text.find("input_influence: identify"), std::string::npos) << text;
  EXPECT_EQ(text.find("gain"), std::string::npos) << text;
  EXPECT_EQ(text.find(FormatShortest(*split.resolved.axes[0].input_influence)), std::string::npos)
      << text;
  const AxisConfig config = LoadAxisConfig(split.files.axes[0]);
  EXPECT_TRUE(config.spec.identify_input_influence);
  EXPECT_FALSE(config.spec.input_influence.has_value());
  EXPECT_EQ(config.spec.probe, 0.5);
  EXPECT_FALSE(AxisConfigOf(split.resolved, 0).spec.input_influence.has_value());
  const AxisLearner learner = MakeAxisLearner(config);
  ASSERT_TRUE(learner.memory().identification.has_value());
  EXPECT_TRUE(learner.memory() == MakeAxisLearner(split.resolved, 0).memory());
  // The plant's file asks for it too, and axis 1 keeps the model's C_iB_i.
  EXPECT_NE(Read(split.files.plant).find("input_influence: identify"), std::string::npos);
  EXPECT_EQ(*LoadAxisConfig(split.files.axes[1]).spec.input_influence,
            *split.resolved.axes[1].input_influence);
}

class SplitTest : public ::testing::TestWithParam<std::pair<const char*, std::vector<std::string>>> {};

TEST_P(SplitTest, EachProcessReadsBackExactlyItsPartOfTheScenario) {
  const FreshDir dir("split");
  const std::string scenario = std::string(DLC_SOURCE_DIR "/scenarios/") + GetParam().first;
  const Split split = SplitOf(scenario, GetParam().second, dir);
  const Scenario& truth = split.resolved;
  ASSERT_EQ(static_cast<int>(split.files.axes.size()), truth.num_axes());

  for (int i = 0; i < truth.num_axes(); ++i) {
    SCOPED_TRACE(split.files.axes[i]);
    const AxisConfig config = LoadAxisConfig(split.files.axes[i]);
    EXPECT_EQ(config.axis, i);
    EXPECT_EQ(config.sample_time, truth.sample_time);
    EXPECT_EQ(config.steps(), truth.steps());
    ASSERT_TRUE(config.spec.input_influence.has_value());
    EXPECT_EQ(*config.spec.input_influence, *truth.axes[i].input_influence);  // full precision
    ExpectSameLearner(MakeAxisLearner(config), MakeAxisLearner(truth, i));
    EXPECT_EQ(config.protocol.mode, truth.protocol.mode);
    EXPECT_EQ(config.protocol.time_scale, truth.protocol.time_scale);
    // Nothing of the plant, nor of another axis's trajectory parameters.
    const std::string text = Read(split.files.axes[i]);
    for (const char* plant_word :
         {"plant:", "subsystems", "coupling", "mass_", "kp_", "joints", ".xml"}) {
      EXPECT_EQ(text.find(plant_word), std::string::npos) << plant_word << " in\n" << text;
    }
  }

  const CoordinatorConfig coordinator = LoadCoordinatorConfig(split.files.coordinator);
  EXPECT_EQ(coordinator.num_axes, truth.num_axes());
  EXPECT_EQ(coordinator.repetitions, truth.repetitions);
  EXPECT_EQ(coordinator.sample_time, truth.sample_time);
  EXPECT_EQ(coordinator.steps(), truth.steps());
  EXPECT_EQ(coordinator.tolerance, truth.tolerance);
  EXPECT_EQ(coordinator.plot_repetitions, truth.plot_repetitions);
  EXPECT_EQ(coordinator.plot_format, truth.plot_format);
  EXPECT_EQ(coordinator.protocol.mode, truth.protocol.mode);
  EXPECT_EQ(coordinator.protocol.time_scale, truth.protocol.time_scale);
  EXPECT_EQ(coordinator.limits.max_error, truth.limits.max_error);
  EXPECT_EQ(coordinator.limits.max_input, truth.limits.max_input);

  // The plant's file is the whole study: run from it, the study is the same bit for bit.
  Scenario from_plant_file = LoadScenario(split.files.plant, {"repetitions=3"});
  Scenario original = truth;
  original.repetitions = 3;
  const RunRecord a = RunInProcessStudy(from_plant_file);
  const RunRecord b = RunInProcessStudy(original);
  ASSERT_EQ(a.repetitions.size(), b.repetitions.size());
  for (std::size_t j = 0; j < a.repetitions.size(); ++j) {
    for (std::size_t i = 0; i < a.repetitions[j].size(); ++i) {
      EXPECT_EQ(a.repetitions[j][i].output, b.repetitions[j][i].output);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, SplitTest,
    ::testing::Values(std::make_pair("example1.yaml",
                                     std::vector<std::string>{"plant.coupling=5",
                                                              "limits.max_error=1e3",
                                                              "limits.max_input=0.25"}),
                      std::make_pair("example2.yaml",
                                     std::vector<std::string>{"sample_time=0.05",
                                                              "protocol.mode=realtime",
                                                              "protocol.time_scale=0.5",
                                                              "plots.format=png"}),
                      std::make_pair("three_axis_chain.yaml",
                                     std::vector<std::string>{"protocol.mode=batch",
                                                              "protocol.time_scale=0"}),
                      std::make_pair("mujoco_polar_robot.yaml", std::vector<std::string>{})));

// A MuJoCo plant's model file is copied beside plant.yaml, which names it by its file name:
// the folder is complete without the scenario's.
TEST(SplitTest, TheModelFileIsCopiedBesideThePlantsFile) {
  const FreshDir dir("split_model");
  const std::string scenario = std::string(DLC_SOURCE_DIR "/scenarios/mujoco_polar_robot.yaml");
  const Split split = SplitOf(scenario, {}, dir);
  EXPECT_EQ(Read((dir / "polar_robot.xml").string()),
            Read(std::string(DLC_SOURCE_DIR "/scenarios/models/polar_robot.xml")));
  const Scenario from_plant_file = LoadScenario(split.files.plant);
  EXPECT_EQ(from_plant_file.plant.mujoco.model, "polar_robot.xml");
  EXPECT_EQ(from_plant_file.plant.mujoco.model_path, (dir / "polar_robot.xml").string());
  for (const std::string& axis_file : split.files.axes) {
    EXPECT_EQ(Read(axis_file).find("polar_robot.xml"), std::string::npos) << Read(axis_file);
  }
}

// A binary STL of one tetrahedron (MuJoCo reads binary STL): 80 bytes of header, the count,
// then per triangle a normal, three vertices and two bytes.
std::string TetrahedronStl() {
  const float vertices[4][3] = {{0, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0}, {0, 0, 0.1f}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string stl(80, ' ');
  const uint32_t count = 4;
  stl.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& face : faces) {
    const float normal[3] = {0, 0, 0};
    stl.append(reinterpret_cast<const char*>(normal), 12);
    for (int v : face) stl.append(reinterpret_cast<const char*>(vertices[v]), 12);
    stl.append(2, '\0');
  }
  return stl;
}

// A model that includes another file and loads a mesh under its meshdir: dlc split copies all
// three with the model's layout, and plant.yaml's plant runs from the split folder alone, the
// source folder gone, as it ran from the scenario.
TEST(SplitTest, WhatTheModelIncludesAndLoadsIsCopiedWithItsLayout) {
  const FreshDir source("split_model_source"), dir("split_model_included");
  std::filesystem::create_directories(source / "parts");
  std::filesystem::create_directories(source / "assets" / "meshes");
  Write((source / "arm.xml").string(),
        "<mujoco><compiler meshdir=\"assets/meshes\"/>"
        "<option timestep=\"0.001\" integrator=\"RK4\" gravity=\"0 0 0\">"
        "<flag contact=\"disable\"/></option>"
        "<asset><mesh name=\"tip\" file=\"tetra.stl\"/></asset>"
        "<!-- <include file=\"parts/unused.xml\"/>: a comment, not an include -->"
        "<worldbody><body name=\"carriage\"><joint name=\"r\" type=\"slide\"/>"
        "<geom size=\"0.1\" mass=\"1\"/><include file=\"parts/link.xml\"/></body>"
        "</worldbody></mujoco>");
  Write((source / "parts" / "link.xml").string(),
        "<mujoco><body name=\"link\"><joint name=\"theta\" type=\"hinge\"/>"
        "<geom size=\"0.3\" mass=\"10\"/><geom type=\"mesh\" mesh=\"tip\" mass=\"0.5\"/>"
        "</body></mujoco>");
  Write((source / "assets" / "meshes" / "tetra.stl").string(), TetrahedronStl());
  const std::string scenario = std::string(DLC_SOURCE_DIR "/scenarios/mujoco_polar_robot.yaml");
  const std::vector<std::string> overrides = {"plant.model=" + (source / "arm.xml").string()};
  const Split split = SplitOf(scenario, overrides, dir);
  for (const char* file : {"arm.xml", "parts/link.xml", "assets/meshes/tetra.stl"}) {
    ASSERT_TRUE(std::filesystem::exists(dir / file)) << file;
    EXPECT_EQ(Read((dir / file).string()), Read((source / file).string())) << file;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "parts" / "unused.xml"));

  const std::unique_ptr<Plant> from_scenario = MakePlant(LoadScenario(scenario, overrides));
  std::filesystem::remove_all(source.path());
  const std::unique_ptr<Plant> from_split = MakePlant(LoadScenario(split.files.plant));
  for (Plant* plant : {from_scenario.get(), from_split.get()}) {
    for (int k = 0; k < plant->steps(); ++k) plant->Step(Eigen::Vector2d(1.0, 0.1 * k));
  }
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(from_split->Measure()[i].position, from_scenario->Measure()[i].position) << i;
  }
}

TEST(SplitTest, TheCoordinatorsTitleNamesTheOverridesLikeSimulatesPlots) {
  const FreshDir dir("split_title");
  const Split split = SplitOf(DLC_SOURCE_DIR "/scenarios/example1.yaml",
                              {"plant.coupling=5", "plots.format=png", "repetitions=7",
                               "plots.repetitions=[1,7]"},
                              dir);
  const CoordinatorConfig coordinator = LoadCoordinatorConfig(split.files.coordinator);
  EXPECT_EQ(coordinator.title, "example1 plant.coupling=5 repetitions=7")
      << "how the plots are drawn is not part of the study's title";
  EXPECT_EQ(coordinator.repetitions, 7);
}

// The one line a bad file gives, from `load`.
template <class Load>
std::string ErrorOf(Load load, const std::string& path) {
  try {
    load(path);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(AxisConfigTest, WrongFilesAreRefusedNamingTheKeyAndTheFix) {
  const FreshDir dir("axis_config_errors");
  const Split split = SplitOf(DLC_SOURCE_DIR "/scenarios/example1.yaml", {}, dir);
  const std::string axis0 = Read(split.files.axes[0]);

  const std::string given_plant = ErrorOf(LoadAxisConfig, split.files.plant);
  EXPECT_NE(given_plant.find("plant: an agent's file holds only its own axis"), std::string::npos)
      << given_plant;

  const std::string with_plant = (dir / "with_plant.yaml").string();
  Write(with_plant, axis0 + "plant: {type: coupled_lti}\n");
  EXPECT_NE(ErrorOf(LoadAxisConfig, with_plant).find(with_plant + ": plant: an agent's file"),
            std::string::npos);

  const std::string coordinator = ErrorOf(LoadAxisConfig, split.files.coordinator);
  EXPECT_NE(coordinator.find("role: this is coordinator's file; axis_agent --config takes "
                             "axis<i>.yaml"),
            std::string::npos)
      << coordinator;
  EXPECT_NE(ErrorOf(LoadCoordinatorConfig, split.files.axes[0])
                .find("role: this is axis_agent's file; coordinator --config takes"),
            std::string::npos);

  const std::string no_role = (dir / "no_role.yaml").string();
  Write(no_role, "axis: 0\nsample_time: 0.02\naxis_spec: {trajectory: s1, input_influence: 1}\n");
  EXPECT_NE(ErrorOf(LoadAxisConfig, no_role).find("role: missing"), std::string::npos);

  const std::string unknown = (dir / "unknown.yaml").string();
  Write(unknown, axis0 + "gain_typo: 3\n");
  EXPECT_NE(ErrorOf(LoadAxisConfig, unknown).find("gain_typo"), std::string::npos);

  const std::string bad_t = (dir / "bad_t.yaml").string();
  Write(bad_t, "role: axis_agent\naxis: 0\nsample_time: -1\n"
               "axis_spec: {trajectory: s1, input_influence: 1}\n");
  EXPECT_NE(ErrorOf(LoadAxisConfig, bad_t).find("sample_time: must be > 0"), std::string::npos);
}

}  // namespace
}  // namespace dlc
