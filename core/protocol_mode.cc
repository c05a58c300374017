#include "core/protocol_mode.h"

#include <stdexcept>

namespace dlc {

ProtocolMode ParseProtocolMode(const std::string& name) {
  if (name == "lockstep") return ProtocolMode::kLockstep;
  if (name == "realtime") return ProtocolMode::kRealtime;
  if (name == "batch") return ProtocolMode::kBatch;
  throw std::invalid_argument("unknown protocol mode '" + name +
                              "' (lockstep | realtime | batch)");
}

std::string ToString(ProtocolMode mode) {
  switch (mode) {
    case ProtocolMode::kLockstep:
      return "lockstep";
    case ProtocolMode::kRealtime:
      return "realtime";
    case ProtocolMode::kBatch:
      return "batch";
  }
  return "?";
}

}  // namespace dlc
