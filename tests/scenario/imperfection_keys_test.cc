// The keys of noise, loads and saturation (plant.noise, plant.load, limits.saturate_input):
// read for every plant type, a number for all axes or one per axis, each bad value refused in
// one line naming the key and the allowed range; the agent's file carries its axis's limit.

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/scenario/process_config.h"
#include "dlc/scenario/scenario.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

const std::string kExample1 = std::string(DLC_SOURCE_DIR) + "/scenarios/example1.yaml";
const std::string kExample2 = std::string(DLC_SOURCE_DIR) + "/scenarios/example2.yaml";
const std::string kMujoco = std::string(DLC_SOURCE_DIR) + "/scenarios/mujoco_polar_robot.yaml";

std::string ErrorOf(const std::string& path, const std::vector<std::string>& overrides) {
  try {
    LoadScenario(path, overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "loaded: " << testing::PrintToString(overrides);
  return "";
}

TEST(ImperfectionKeysTest, EveryPlantTypeReadsThemScalarOrPerAxis) {
  for (const std::string& path : {kExample1, kExample2, kMujoco}) {
    SCOPED_TRACE(path);
    const Scenario s = LoadScenario(
        path, {"plant.noise.seed=12", "plant.noise.output_std=[0.001, 0.002]",
               "plant.noise.disturbance_std=0.5", "plant.load.amplitude=[1, 2]",
               "plant.load.frequency=3", "limits.saturate_input=[10, 20]"});
    const PlantImperfections& p = s.plant.imperfections;
    EXPECT_EQ(p.seed, 12u);
    EXPECT_EQ(p.output_std, (std::vector<double>{0.001, 0.002}));
    EXPECT_EQ(p.disturbance_std, (std::vector<double>{0.5, 0.5}));
    ASSERT_EQ(p.load.size(), 2u);
    EXPECT_EQ(p.load[1].amplitude, 2.0);
    EXPECT_EQ(p.load[0].frequency, 3.0);
    EXPECT_EQ(p.load[0].offset, 0.0);
    EXPECT_EQ(p.saturate_input, (std::vector<double>{10, 20}));
    EXPECT_TRUE(p.any());
    EXPECT_TRUE(p.saturates());
  }
  const Scenario plain = LoadScenario(kExample1);
  EXPECT_FALSE(plain.plant.imperfections.any());
  EXPECT_TRUE(plain.plant.imperfections.output_std.empty());
}

TEST(ImperfectionKeysTest, BadValuesAreRefusedInOneLineNamingTheKeyAndTheRange) {
  struct Bad {
    std::string set, key, range;
  };
  const std::vector<Bad> bad = {
      {"plant.noise.output_std=-0.1", "plant.noise.output_std", ">= 0"},
      {"plant.noise.output_std=[0.1, -1]", "plant.noise.output_std.1", ">= 0"},
      {"plant.noise.output_std=[0.1, 0.2, 0.3]", "plant.noise.output_std", "one per axis"},
      {"plant.noise.output_std=loud", "plant.noise.output_std", "number"},
      {"plant.noise.disturbance_std=-2", "plant.noise.disturbance_std", ">= 0"},
      {"plant.noise.seed=-1", "plant.noise.seed", "from 0 to 2^53"},
      {"plant.noise.seed=1.5", "plant.noise.seed", "whole number"},
      {"plant.noise.level=1", "plant.noise.level", "output_std"},
      {"plant.load.frequency=-1", "plant.load.frequency", ">= 0 [Hz]"},
      {"plant.load.amplitude=[1]", "plant.load.amplitude", "one per axis"},
      {"plant.load.shape=s1", "plant.load.shape", "amplitude"},
      {"limits.saturate_input=-5", "limits.saturate_input", ">= 0"},
      {"limits.saturate_input=[1, .inf]", "limits.saturate_input.1", "finite"},
  };
  for (const Bad& b : bad) {
    const std::string message = ErrorOf(kExample1, {b.set});
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    // "FILE: KEY: ..." for a value, "FILE: KEY (from --set): unknown key; ..." for a key.
    EXPECT_TRUE(message.find(": " + b.key + ":") != std::string::npos ||
                message.find(": " + b.key + " (from --set):") != std::string::npos)
        << b.set << " -> " << message;
    EXPECT_NE(message.find(b.range), std::string::npos) << b.set << " -> " << message;
  }
}

TEST(ImperfectionKeysTest, TheAgentsFileCarriesItsAxisLimit) {
  const test::FreshDir dir("imperfection_split");
  const Scenario s = LoadScenario(kExample1, {"limits.saturate_input=[2.5, 0]"});
  const SplitFiles files =
      WriteSplit(kExample1, {"limits.saturate_input=[2.5, 0]"}, s, dir.string());
  EXPECT_EQ(LoadAxisConfig(files.axes[0]).saturate_input, 2.5);
  EXPECT_EQ(LoadAxisConfig(files.axes[1]).saturate_input, 0.0);
  EXPECT_EQ(AxisConfigOf(s, 0).saturate_input, 2.5);
  // The plant's file is the whole scenario: it keeps the limit and the noise.
  EXPECT_EQ(LoadPlantConfig(files.plant).plant.imperfections.saturate_input,
            (std::vector<double>{2.5, 0}));

  std::ofstream(files.axes[1], std::ios::app) << "saturate_input: -1\n";
  try {
    LoadAxisConfig(files.axes[1]);
    ADD_FAILURE() << "a negative limit loaded";
  } catch (const ScenarioError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(": saturate_input:"), std::string::npos) << message;
    EXPECT_NE(message.find(">= 0"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace dlc
