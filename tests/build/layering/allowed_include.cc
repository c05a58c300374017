// The control of upward_include.cc: the same target including a header of its own layer builds,
// so upward_include.cc fails for its include and nothing else.
#include "dlc/common/text_format.h"

int AllowedInclude() { return 0; }
