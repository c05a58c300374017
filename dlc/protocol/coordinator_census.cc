#include "dlc/protocol/coordinator_census.h"

#include <algorithm>

namespace dlc {

std::string CoordinatorCensus::Hear(std::int64_t session, std::int64_t instance) {
  const Writer writer{session, instance};
  if (!heard_.empty() && heard_.back() == writer) return "";
  const auto known = std::find(heard_.begin(), heard_.end(), writer);
  if (known == heard_.end()) {
    heard_.push_back(writer);
    return "";
  }
  // Heard again after another writer: both are alive. Keep the latest last.
  const Writer other = heard_.back();
  heard_.erase(known);
  heard_.push_back(writer);
  if (named_) return "";
  named_ = true;
  if (other.session != session) {
    return "two coordinators are writing " + channel_ + ": session " + std::to_string(session) +
           " and session " + std::to_string(other.session) +
           " (another run on this LCM network, or a coordinator started twice): each process "
           "keeps to its own session; stop the coordinator that is not this run's";
  }
  return "two writers with the coordinator's key are writing " + channel_ + " in session " +
         std::to_string(session) +
         ": a coordinator started twice with the same --session; stop the one that is not this "
         "run's";
}

}  // namespace dlc
