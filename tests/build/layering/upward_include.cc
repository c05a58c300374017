// A file of the common layer that includes a header of a layer above it (scenario): it must
// not compile (tests/build/layering_check_can_fail.sh), since a target sees only the headers of
// its own layer and of the layers it links (cmake/dlc_layers.cmake).
#include "dlc/scenario/scenario.h"

int UpwardInclude() { return 0; }
