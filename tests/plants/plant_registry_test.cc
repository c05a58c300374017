// dlc_plant's factory table (dlc/plants/plant_registry.h) builds exactly the plant types core
// knows, refuses one it has no model for, and every model offers what its core descriptor says.
#include "dlc/plants/plant_registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dlc/scenario/plant_types.h"
#include "dlc/scenario/scenario.h"

namespace dlc {
namespace {

using ::testing::HasSubstr;

const std::string kExample1 = std::string(DLC_SOURCE_DIR) + "/scenarios/example1.yaml";
const std::string kExample2 = std::string(DLC_SOURCE_DIR) + "/scenarios/example2.yaml";
const std::string kChain = std::string(DLC_SOURCE_DIR) + "/scenarios/three_axis_chain.yaml";

TEST(PlantRegistryTest, EveryCoreTypeHasAFactoryAndEveryFactoryACoreType) {
  EXPECT_TRUE(PlantTypesWithoutFactory(BuiltinPlantFactories()).empty());
  for (const auto& [name, factory] : BuiltinPlantFactories()) {
    EXPECT_NE(FindPlantType(name), nullptr) << name << " has a factory but no core descriptor";
    EXPECT_NE(factory, nullptr) << name;
  }
}

TEST(PlantRegistryTest, ATypeKnownToTheSchemaButWithoutFactoryIsRefused) {
  PlantFactories without_robot = BuiltinPlantFactories();
  without_robot.erase("polar_robot");
  EXPECT_EQ(PlantTypesWithoutFactory(without_robot), (std::vector<std::string>{"polar_robot"}));

  const Scenario robot = LoadScenario(kExample2);  // valid for core
  try {
    MakePlant(robot, without_robot);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr(kExample2 + ": plant.type: polar_robot has no plant model"));
    EXPECT_THAT(e.what(), HasSubstr("use one of coupled_lti"));
  }
  // The other types still build from the same table.
  EXPECT_EQ(MakePlant(LoadScenario(kExample1), without_robot)->num_axes(), 2);
}

TEST(PlantRegistryTest, EachModelOffersWhatItsDescriptorSays) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {kExample1, {}},
      {kChain, {}},
      {kExample2, {"plant.model=nonlinear"}},
      {kExample2, {"plant.model=linearized"}},
      {std::string(DLC_SOURCE_DIR) + "/scenarios/mujoco_polar_robot.yaml", {}},
  };
  for (const auto& [path, overrides] : cases) {
    SCOPED_TRACE(path + (overrides.empty() ? "" : " " + overrides[0]));
    const Scenario scenario = LoadScenario(path, overrides);
    const PlantTypeDescriptor& type = PlantTypeOf(scenario.plant);
    const std::unique_ptr<Plant> plant = MakePlant(scenario);
    EXPECT_EQ(plant->num_axes(), type.num_axes(scenario.plant));
    EXPECT_EQ(plant->has_velocity(), type.has_velocity);
    // Sampled continuous: B(k) of the sampled model changes along the maneuver.
    const SampledLinearModel sampled = plant->Linearize(OutputKind::kPosition);
    bool varies = false;
    for (const Eigen::MatrixXd& B : sampled.B) varies = varies || !B.isApprox(sampled.B[0]);
    EXPECT_EQ(varies, type.sampled_continuous);
  }
}

}  // namespace
}  // namespace dlc
