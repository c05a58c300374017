#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "dlc/transport/bus.h"

namespace dlc {

/// The clock the repetition protocol's endpoints reason with. Endpoints never read it
/// themselves: every handler is given `now`, so tests drive time explicitly.
using ProtocolClock = BusClock;

/// Why a protocol message was dropped. Every endpoint counts them; none of them changes state.
struct IgnoredMessages {
  int64_t foreign_session = 0;  ///< another run's session (or no session bound yet)
  int64_t stale = 0;            ///< an earlier repetition or step than the one running
  int64_t duplicate = 0;        ///< already applied (answered again where the protocol says so)
  int64_t out_of_range = 0;     ///< a later repetition/step than possible, bad axis or size
  /// Well addressed but refused for what it says: a non-finite number, a report whose errors
  /// are not those of its own samples.
  int64_t rejected = 0;
  /// A duplicate that disagrees with what was already applied (the first is kept): a forgery
  /// or a broken peer, since a retransmission repeats the same value.
  int64_t conflicting = 0;
  /// An input that does not carry the nonce of the output or history it answers: stray, early
  /// (sent before the output it claims to answer existed) or forged.
  int64_t unbound = 0;

  /// Every message ignored, whatever the reason.
  int64_t total() const {
    return foreign_session + stale + duplicate + out_of_range + rejected + conflicting + unbound;
  }
  /// One line: the total, then each reason's count, e.g. "ignored 3 (foreign session 1, ...)".
  std::string ToString() const {
    return "ignored " + std::to_string(total()) + " (foreign session " +
           std::to_string(foreign_session) + ", stale " + std::to_string(stale) +
           ", duplicate " + std::to_string(duplicate) + ", out of range " +
           std::to_string(out_of_range) + ", rejected " + std::to_string(rejected) +
           ", conflicting " + std::to_string(conflicting) + ", unbound " +
           std::to_string(unbound) + ")";
  }
};

}  // namespace dlc
