#pragma once

#include <cstdint>

namespace dlc {

/// A new random session id, non-zero: the run's id that every process is given (dlc launch),
/// or that the coordinator draws when started without one.
int64_t NewSessionId();

}  // namespace dlc
