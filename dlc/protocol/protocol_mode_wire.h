#pragma once

#include <cstdint>
#include <string>

#include "dlc/common/protocol_mode.h"
#include "dlc/repetition_t.hpp"

namespace dlc {

/// protocol.mode as repetition_t.mode says it.
inline int8_t WireMode(ProtocolMode mode) {
  switch (mode) {
    case ProtocolMode::kLockstep:
      return repetition_t::LOCKSTEP;
    case ProtocolMode::kRealtime:
      return repetition_t::REALTIME;
    case ProtocolMode::kBatch:
      return repetition_t::BATCH;
  }
  return -1;
}

/// The name of a repetition_t.mode value, for error lines ("mode 7" when it is none).
inline std::string WireModeName(int8_t mode) {
  for (ProtocolMode m : ProtocolModes()) {
    if (WireMode(m) == mode) return ToString(m);
  }
  return "mode " + std::to_string(mode);
}

}  // namespace dlc
