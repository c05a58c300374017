#pragma once

#include "dlc/scenario/plant_types.h"

namespace dlc {

/// mujoco: a model file (MJCF or URDF) stepped with MuJoCo, one hinge or slide joint per axis
/// (MujocoSpec). Only the keys are read here: the model file is opened by the plant
/// (dlc/plants/mujoco/mujoco_plant.h), so the scenario layer needs no MuJoCo.
const PlantTypeDescriptor& MujocoType();

}  // namespace dlc
