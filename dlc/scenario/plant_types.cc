#include "dlc/scenario/plant_types.h"

#include <stdexcept>

#include "dlc/scenario/plant_imperfections.h"
#include "dlc/scenario/plant_types/coupled_lti_type.h"
#include "dlc/scenario/plant_types/mujoco_type.h"
#include "dlc/scenario/plant_types/polar_robot_type.h"

namespace dlc {
namespace {

// Every plant type's map also holds the keys of what a real plant adds to its dynamics (noise,
// load: dlc/scenario/plant_imperfections.h), which Plant applies for every type alike.
PlantTypeDescriptor WithImperfections(PlantTypeDescriptor type) {
  type.keys.insert(type.keys.end(), kPlantImperfectionKeys.begin(), kPlantImperfectionKeys.end());
  type.nested_keys["noise"] = kPlantNoiseKeys;
  type.nested_keys["load"] = kPlantLoadKeys;
  return type;
}

}  // namespace

const std::vector<PlantTypeDescriptor>& PlantTypes() {
  // A new plant type is one line here, one PlantSpec::Type, and one factory in
  // dlc/plants/plant_registry.cc (plant_registry_test fails until it exists).
  static const std::vector<PlantTypeDescriptor> types = {
      WithImperfections(CoupledLtiType()), WithImperfections(PolarRobotType()),
      WithImperfections(MujocoType())};
  return types;
}

std::vector<std::string> PlantTypeNames() {
  std::vector<std::string> names;
  for (const PlantTypeDescriptor& type : PlantTypes()) names.push_back(type.name);
  return names;
}

const PlantTypeDescriptor* FindPlantType(const std::string& name) {
  for (const PlantTypeDescriptor& type : PlantTypes()) {
    if (type.name == name) return &type;
  }
  return nullptr;
}

const PlantTypeDescriptor& PlantTypeOf(const PlantSpec& spec) {
  for (const PlantTypeDescriptor& type : PlantTypes()) {
    if (type.type == spec.type) return type;
  }
  throw std::logic_error("PlantTypeOf: PlantSpec::Type " +
                         std::to_string(static_cast<int>(spec.type)) +
                         " has no descriptor in dlc/scenario/plant_types.cc");
}

}  // namespace dlc
