#include "dlc/common/protocol_mode.h"

#include <stdexcept>

namespace dlc {

const std::vector<ProtocolMode>& ProtocolModes() {
  static const std::vector<ProtocolMode> modes = {ProtocolMode::kLockstep, ProtocolMode::kRealtime,
                                                  ProtocolMode::kBatch};
  return modes;
}

std::vector<std::string> ProtocolModeNames() {
  std::vector<std::string> names;
  for (ProtocolMode mode : ProtocolModes()) names.push_back(ToString(mode));
  return names;
}

ProtocolMode ParseProtocolMode(const std::string& name) {
  for (ProtocolMode mode : ProtocolModes()) {
    if (ToString(mode) == name) return mode;
  }
  std::string known;
  for (const std::string& each : ProtocolModeNames()) known += (known.empty() ? "" : " | ") + each;
  throw std::invalid_argument("unknown protocol mode '" + name + "' (" + known + ")");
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
