#pragma once

#include "dlc/scenario/plant_types.h"

namespace dlc {

/// coupled_lti: Example 1 generalized, N coupled LTI subsystems, one axis each (CoupledLtiSpec).
const PlantTypeDescriptor& CoupledLtiType();

}  // namespace dlc
