#pragma once

#include "dlc/scenario/plant_types.h"

namespace dlc {

/// polar_robot: Example 2, the polar robot with joint servos, axes r and theta (PolarRobotSpec).
const PlantTypeDescriptor& PolarRobotType();

}  // namespace dlc
