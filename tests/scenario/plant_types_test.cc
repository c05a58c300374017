// The plant type registry of core (dlc/scenario/plant_types.h) is the one source of what a plant type's
// scenario holds and offers: its keys, axis count, velocity output and sampled-continuous
// capability reach validation, --set and analyze only through its descriptor.
#include "dlc/scenario/plant_types.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "dlc/scenario/scenario.h"
#include "dlc/scenario/scenario_schema.h"

namespace dlc {
namespace {

const std::string kExample1 = std::string(DLC_SOURCE_DIR) + "/scenarios/example1.yaml";
const std::string kExample2 = std::string(DLC_SOURCE_DIR) + "/scenarios/example2.yaml";
const std::string kChain = std::string(DLC_SOURCE_DIR) + "/scenarios/three_axis_chain.yaml";

std::string ErrorOf(const std::string& path, const std::vector<std::string>& overrides) {
  try {
    LoadScenario(path, overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " loaded without error";
  return "";
}

TEST(PlantTypesTest, EveryTypeIsFoundByItsNameAndByItsSpec) {
  std::set<std::string> names;
  std::set<PlantSpec::Type> types;
  for (const PlantTypeDescriptor& type : PlantTypes()) {
    EXPECT_TRUE(names.insert(type.name).second) << "two types named " << type.name;
    EXPECT_TRUE(types.insert(type.type).second) << type.name << " shares its PlantSpec::Type";
    EXPECT_EQ(FindPlantType(type.name), &type);
    PlantSpec spec;
    spec.type = type.type;
    EXPECT_EQ(&PlantTypeOf(spec), &type);
    ASSERT_NE(type.read, nullptr);
    ASSERT_NE(type.num_axes, nullptr);
    ASSERT_NE(type.describe_axes, nullptr);
  }
  EXPECT_EQ(PlantTypeNames(), (std::vector<std::string>{"coupled_lti", "polar_robot", "mujoco"}));
  EXPECT_EQ(FindPlantType("scara"), nullptr);
}

TEST(PlantTypesTest, ASpecTypeWithoutDescriptorIsALogicError) {
  PlantSpec spec;
  spec.type = static_cast<PlantSpec::Type>(99);
  EXPECT_THROW(PlantTypeOf(spec), std::logic_error);
}

TEST(PlantTypesTest, TheSchemaTakesThePlantKeysFromTheDescriptors) {
  std::set<std::string> all_plant_keys;
  for (const PlantTypeDescriptor& type : PlantTypes()) {
    // The very vector of the descriptor, not a copy kept elsewhere.
    EXPECT_EQ(MapKeys("plant", type.name), &type.keys) << type.name;
    all_plant_keys.insert(type.keys.begin(), type.keys.end());
    for (const auto& [nested, keys] : type.nested_keys) {
      ASSERT_NE(MapKeys("plant." + nested), nullptr) << nested;
      EXPECT_EQ(*MapKeys("plant." + nested), keys);
    }
  }
  const std::vector<std::string>* any_type = MapKeys("plant");
  ASSERT_NE(any_type, nullptr);
  EXPECT_EQ(std::set<std::string>(any_type->begin(), any_type->end()), all_plant_keys);
  EXPECT_TRUE(IsListOfMaps("plant.subsystems"));  // from coupled_lti's "subsystems.#"
  EXPECT_TRUE(IsListOfMaps("axes"));
  EXPECT_FALSE(IsListOfMaps("plant.coupling_matrix"));
}

TEST(PlantTypesTest, TheAxisCountComesFromTheDescriptor) {
  const Scenario chain = LoadScenario(kChain);
  const PlantTypeDescriptor& lti = PlantTypeOf(chain.plant);
  EXPECT_EQ(lti.name, "coupled_lti");
  EXPECT_EQ(lti.num_axes(chain.plant), 3);
  EXPECT_EQ(chain.num_axes(), 3);

  const Scenario robot = LoadScenario(kExample2);
  const PlantTypeDescriptor& polar = PlantTypeOf(robot.plant);
  EXPECT_EQ(polar.num_axes(robot.plant), 2);
  // A third axis on the robot: the error is the descriptor's account of its axes.
  const std::string error = ErrorOf(kExample2, {"axes.2.trajectory=s1"});
  EXPECT_NE(error.find("axes: has 3 items but the plant " + polar.describe_axes(robot.plant) +
                       "; give one axis per plant input"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("polar_robot has 2 joints (r, theta)"), std::string::npos) << error;
}

TEST(PlantTypesTest, VelocityOutputOnlyForTypesThatMeasureIt) {
  std::vector<std::string> with_velocity;
  for (const PlantTypeDescriptor& type : PlantTypes()) {
    if (type.has_velocity) with_velocity.push_back(type.name);
  }
  EXPECT_EQ(with_velocity, (std::vector<std::string>{"polar_robot", "mujoco"}));
  for (const std::string& path : {kExample1, kExample2, kChain}) {
    const PlantTypeDescriptor& type = PlantTypeOf(LoadScenario(path).plant);
    if (type.has_velocity) {
      EXPECT_EQ(LoadScenario(path, {"learning.output=velocity"}).learning.output,
                OutputKind::kVelocity);
    } else {
      const std::string error = ErrorOf(path, {"learning.output=velocity"});
      EXPECT_NE(error.find("learning.output: velocity needs a plant that measures velocities "
                           "(polar_robot, mujoco); the " + type.name + " plant has position outputs only"),
                std::string::npos)
          << error;
    }
  }
}

TEST(PlantTypesTest, OnlyTheSampledContinuousTypeHasTimeVaryingModels) {
  EXPECT_FALSE(FindPlantType("coupled_lti")->sampled_continuous);
  EXPECT_TRUE(FindPlantType("polar_robot")->sampled_continuous);
}

}  // namespace
}  // namespace dlc
