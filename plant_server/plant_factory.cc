#include <memory>
#include <string>

#include "plant_server/coupled_lti_plant.h"
#include "plant_server/plant.h"
#include "plant_server/polar_robot_plant.h"

namespace dlc {

std::unique_ptr<Plant> MakePlant(const Scenario& scenario) {
  const PlantSpec& plant = scenario.plant;
  const int axes = scenario.num_axes();
  switch (plant.type) {
    case PlantSpec::Type::kCoupledLti: {
      const int subsystems = static_cast<int>(plant.lti.subsystems.size());
      if (axes != subsystems) {
        throw ScenarioError("axes: the coupled_lti plant has " + std::to_string(subsystems) +
                            " subsystems, so the scenario needs " + std::to_string(subsystems) +
                            " axes, got " + std::to_string(axes));
      }
      return std::make_unique<CoupledLtiPlant>(plant.lti, scenario.sample_time, scenario.steps());
    }
    case PlantSpec::Type::kPolarRobot:
      if (axes != 2) {
        throw ScenarioError("axes: polar_robot needs 2 axes (r, θ), got " + std::to_string(axes));
      }
      // Each axis's desired trajectory is also its joint servo's reference.
      return std::make_unique<PolarRobotPlant>(plant.robot, scenario.axes[0].trajectory,
                                               scenario.axes[1].trajectory, scenario.sample_time,
                                               scenario.steps());
  }
  throw ScenarioError("plant.type: unknown plant type");
}

}  // namespace dlc
