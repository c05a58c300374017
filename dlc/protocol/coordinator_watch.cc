#include "dlc/protocol/coordinator_watch.h"

#include "dlc/common/text_format.h"

namespace dlc {

std::string CoordinatorWatch::Silence(TimePoint now) const {
  if (now < deadline()) return "";
  if (!bound_) {
    return "no START on " + channel_ + " within " + FormatSeconds(timeout_) +
           ": is the coordinator running (same --lcm-url)?";
  }
  return "no message on " + channel_ + " for " + FormatSeconds(timeout_) +
         ": the coordinator is gone";
}

}  // namespace dlc
