// The mujoco plant type's descriptor (dlc/scenario/plant_types/mujoco_type.h): its keys, how
// they are read (the model relative to the scenario), the axis count and labels. Nothing here
// opens the model file: the scenario layer knows no MuJoCo (tests/plants/mujoco_plant_test.cc
// loads the models).
#include "dlc/scenario/plant_types/mujoco_type.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "dlc/scenario/scenario.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

const std::string kShipped = std::string(DLC_SOURCE_DIR) + "/scenarios/mujoco_polar_robot.yaml";

std::string ErrorOf(const std::vector<std::string>& overrides) {
  try {
    LoadScenario(kShipped, overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "loaded without error";
  return "";
}

TEST(MujocoTypeTest, TheShippedScenarioReadsIntoTheSpec) {
  const Scenario s = LoadScenario(kShipped);
  ASSERT_EQ(s.plant.type, PlantSpec::Type::kMujoco);
  EXPECT_EQ(PlantTypeOf(s.plant).name, MujocoType().name);
  const MujocoSpec& spec = s.plant.mujoco;
  EXPECT_EQ(spec.model, "models/polar_robot.xml");
  EXPECT_EQ(spec.model_path, std::string(DLC_SOURCE_DIR) + "/scenarios/models/polar_robot.xml");
  EXPECT_EQ(spec.joints, (std::vector<std::string>{"r", "theta"}));
  EXPECT_EQ(spec.kp, (std::vector<double>{985.6, 450.9}));
  EXPECT_EQ(spec.kd, (std::vector<double>{443.5, 182.2}));
  EXPECT_TRUE(spec.keyframe.empty());
  EXPECT_TRUE(spec.qpos.empty());
  EXPECT_TRUE(spec.qvel.empty());
  EXPECT_EQ(MujocoType().num_axes(s.plant), 2);
  EXPECT_EQ(spec.units, (std::vector<std::string>{"m", "rad"}));
  // The joint names label the axes, plant.units gives their units.
  EXPECT_EQ(s.axes[0].label, (AxisLabel{"r", "m"}));
  EXPECT_EQ(s.axes[1].label, (AxisLabel{"theta", "rad"}));
  const Scenario velocity = LoadScenario(kShipped, {"learning.output=velocity"});
  EXPECT_EQ(velocity.axes[0].label, (AxisLabel{"dr/dt", "m/s"}));
  EXPECT_EQ(velocity.axes[1].label, (AxisLabel{"dtheta/dt", "rad/s"}));
  EXPECT_TRUE(MujocoType().has_velocity);
}

TEST(MujocoTypeTest, LabelsNameTheJointOrItsRate) {
  const Scenario s = LoadScenario(kShipped, {"plant.units="});  // no units
  EXPECT_EQ(MujocoType().axis_label(s.plant, 1, OutputKind::kPosition), (AxisLabel{"theta", ""}));
  EXPECT_EQ(MujocoType().axis_label(s.plant, 0, OutputKind::kVelocity), (AxisLabel{"dr/dt", ""}));
  // A name that cannot label an axis (a comma goes into axes.csv) falls back to y<axis>.
  PlantSpec odd = s.plant;
  odd.mujoco.joints[1] = "a,b";
  EXPECT_EQ(MujocoType().axis_label(odd, 1, OutputKind::kPosition), GenericAxisLabel(1));
}

TEST(MujocoTypeTest, AnAbsoluteModelPathIsKept) {
  const Scenario s = LoadScenario(kShipped, {"plant.model=/opt/robots/arm.xml"});
  EXPECT_EQ(s.plant.mujoco.model_path, "/opt/robots/arm.xml");
}

TEST(MujocoTypeTest, TheInitialStateIsAKeyframeOrQposAndQvel) {
  const Scenario key = LoadScenario(kShipped, {"plant.keyframe=home"});
  EXPECT_EQ(key.plant.mujoco.keyframe, "home");
  const Scenario q = LoadScenario(kShipped, {"plant.qpos=[0.1, 0.4]", "plant.qvel=[0, 0]"});
  EXPECT_EQ(q.plant.mujoco.qpos, (std::vector<double>{0.1, 0.4}));
  EXPECT_EQ(q.plant.mujoco.qvel, (std::vector<double>{0.0, 0.0}));
  EXPECT_NE(ErrorOf({"plant.keyframe=home", "plant.qpos=[0, 0.4]"})
                .find("plant.qpos: give plant.keyframe or plant.qpos/plant.qvel, not both"),
            std::string::npos);
}

TEST(MujocoTypeTest, BadKeysAreNamed) {
  EXPECT_NE(ErrorOf({"plant.kp=[1, 2, 3]"})
                .find("plant.kp: has 3 values but plant.joints names 2 joints; give one per joint"),
            std::string::npos);
  EXPECT_NE(ErrorOf({"plant.kd=[1, -2]"}).find("plant.kd.1: must be >= 0 (got -2)"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf({"plant.units=[m]"})
          .find("plant.units: has 1 units but plant.joints names 2 joints; give one per joint"),
      std::string::npos);
  EXPECT_NE(ErrorOf({"plant.units=[m, 'a,b']"}).find("plant.units.1: "), std::string::npos);
  EXPECT_NE(ErrorOf({"plant.joints=[r, r]"}).find("plant.joints.1: joint 'r' is named twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf({"plant.joints=[]"}).find("plant.joints: expected a non-empty list"),
            std::string::npos);
  EXPECT_NE(ErrorOf({"plant.model=''"}).find("plant.model: names no model file"),
            std::string::npos);
  EXPECT_NE(ErrorOf({"plant.mass_base=3"}).find("plant.mass_base"), std::string::npos);
  // One axis per joint: the count is the descriptor's, the error lists the joints.
  EXPECT_NE(ErrorOf({"plant.joints=[r]", "plant.kp=[1]", "plant.kd=[1]", "plant.units=[m]"})
                .find("axes: has 2 items but the plant mujoco has 1 joints (r of plant.joints)"),
            std::string::npos);
}

}  // namespace
}  // namespace dlc
