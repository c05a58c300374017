#include "dlc/plants/plant_registry.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dlc/scenario/plant_types/coupled_lti_type.h"
#include "dlc/scenario/plant_types.h"
#include "dlc/scenario/plant_types/mujoco_type.h"
#include "dlc/scenario/plant_types/polar_robot_type.h"
#include "dlc/scenario/yaml_view.h"
#include "dlc/plants/coupled_lti/coupled_lti_plant.h"
#include "dlc/plants/mujoco/mujoco_plant.h"
#include "dlc/plants/polar_robot/polar_robot_plant.h"

namespace dlc {
namespace {

std::unique_ptr<Plant> MakeCoupledLtiPlant(const Scenario& scenario) {
  const PlantSpec& plant = scenario.plant;
  const int axes = scenario.num_axes();
  const int subsystems = PlantTypeOf(plant).num_axes(plant);
  if (axes != subsystems) {
    throw ScenarioError("axes: the coupled_lti plant has " + std::to_string(subsystems) +
                        " subsystems, so the scenario needs " + std::to_string(subsystems) +
                        " axes, got " + std::to_string(axes));
  }
  return std::make_unique<CoupledLtiPlant>(plant.lti, scenario.sample_time, scenario.steps());
}

std::unique_ptr<Plant> MakePolarRobotPlant(const Scenario& scenario) {
  const PlantSpec& plant = scenario.plant;
  const int axes = scenario.num_axes();
  const int joints = PlantTypeOf(plant).num_axes(plant);
  if (axes != joints) {
    throw ScenarioError("axes: polar_robot needs " + std::to_string(joints) +
                        " axes (r, θ), got " + std::to_string(axes));
  }
  // Each axis's desired trajectory is also its joint servo's reference.
  return std::make_unique<PolarRobotPlant>(plant.robot, scenario.axes[0].trajectory,
                                           scenario.axes[1].trajectory, scenario.sample_time,
                                           scenario.steps());
}

std::unique_ptr<Plant> MakeMujocoPlant(const Scenario& scenario) {
  // LoadScenario has checked one axis per joint; each axis's trajectory is its servo's reference.
  std::vector<Trajectory> references;
  for (const AxisSpec& axis : scenario.axes) references.push_back(axis.trajectory);
  try {
    return std::make_unique<MujocoPlant>(scenario.plant.mujoco, std::move(references),
                                         scenario.sample_time, scenario.steps());
  } catch (const ScenarioError& e) {
    // The model's problems are the scenario's: name its file as LoadScenario's errors do.
    if (scenario.source.empty()) throw;
    throw ScenarioError(scenario.source + ": " + e.what());
  }
}

}  // namespace

const PlantFactories& BuiltinPlantFactories() {
  static const PlantFactories factories = {
      {CoupledLtiType().name, MakeCoupledLtiPlant},
      {PolarRobotType().name, MakePolarRobotPlant},
      {MujocoType().name, MakeMujocoPlant},
  };
  return factories;
}

std::vector<std::string> PlantTypesWithoutFactory(const PlantFactories& factories) {
  std::vector<std::string> missing;
  for (const PlantTypeDescriptor& type : PlantTypes()) {
    if (factories.count(type.name) == 0) missing.push_back(type.name);
  }
  return missing;
}

std::unique_ptr<Plant> MakePlant(const Scenario& scenario, const PlantFactories& factories) {
  const std::string& type = PlantTypeOf(scenario.plant).name;
  const auto factory = factories.find(type);
  if (factory == factories.end()) {
    std::vector<std::string> buildable;
    for (const auto& [name, unused] : factories) buildable.push_back(name);
    throw ScenarioError(
        (scenario.source.empty() ? std::string() : scenario.source + ": ") + "plant.type: " +
        type + " has no plant model in this build (no factory in dlc/plants/plant_registry.cc); "
        "use one of " + Join(buildable));
  }
  std::unique_ptr<Plant> plant = factory->second(scenario);
  // Here, for every type: noise, loads and saturation are the Plant's, not the type's.
  if (plant->num_axes() == scenario.num_axes()) plant->SetImperfections(scenario.plant.imperfections);
  return plant;
}

std::unique_ptr<Plant> MakePlant(const Scenario& scenario) {
  return MakePlant(scenario, BuiltinPlantFactories());
}

}  // namespace dlc
