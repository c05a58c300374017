#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace dlc {

/// Who writes DLC_REPETITION. A run has one coordinator; a second one (another run's on the
/// same LCM network, or one started twice with the same key set) writes there too, and each
/// process's session keeps it from the run, but nobody would know why the second run stalls.
/// Fed every message that passed authentication, this names both writers once.
///
/// A writer is a session and an instance (auth_t.instance; 0 without keys, where two
/// coordinators of one session cannot be told apart). Two writers count as alive together when
/// one is heard again after the other: a coordinator restarted (same session, new instance)
/// or a run that ended before the next began is never heard again, and is not named.
class CoordinatorCensus {
 public:
  /// `channel`: the repetition channel, named in the notice.
  explicit CoordinatorCensus(std::string channel) : channel_(std::move(channel)) {}

  /// A message of `session` from writer `instance`. Returns the one-line notice the first time
  /// two writers are heard alive together, else "".
  std::string Hear(std::int64_t session, std::int64_t instance);

 private:
  struct Writer {
    std::int64_t session = 0;
    std::int64_t instance = 0;
    bool operator==(const Writer& other) const {
      return session == other.session && instance == other.instance;
    }
  };

  std::string channel_;
  std::vector<Writer> heard_;  // in the order first heard
  bool named_ = false;
};

}  // namespace dlc
