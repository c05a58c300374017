#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace dlc {

/// Faults a FaultyBus injects into what it receives, to test a protocol against a bad network
/// without one: each message, independently per subscription, is duplicated with probability
/// `duplicate`; each copy is then lost with probability `drop`, or else held back with
/// probability `delay` for a uniform time in (0, max_delay] (so messages get reordered).
/// Draws come from a generator seeded with `seed`: a plan replays the same decisions for the
/// same sequence of messages.
struct FaultPlan {
  double drop = 0;       ///< probability that a copy is lost, in [0, 1]
  double duplicate = 0;  ///< probability that a message is delivered twice, in [0, 1]
  double delay = 0;      ///< probability that a copy is held back, in [0, 1]
  std::chrono::microseconds max_delay{0};  ///< longest hold of a delayed copy
  std::uint64_t seed = 1;  ///< seeds the generator of every decision

  /// True when the plan changes anything.
  bool active() const { return drop > 0 || duplicate > 0 || (delay > 0 && max_delay.count() > 0); }

  /// Parses "drop=0.1,duplicate=0.05,delay=0.2,max_delay_ms=5,seed=7" (any subset, any order;
  /// "" = no faults). Throws std::invalid_argument naming the bad item and the accepted keys.
  static FaultPlan Parse(const std::string& spec);

  /// Parse($DLC_LCM_FAULTS), or no faults when it is unset: lets a test inject faults into
  /// real processes without their cooperation. Throws like Parse, naming the variable.
  static FaultPlan FromEnvironment();
};

}  // namespace dlc
