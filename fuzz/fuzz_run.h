#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dlc/common/protocol_mode.h"
#include "dlc/scenario/scenario.h"

namespace dlc {
namespace fuzz {

// What the endpoint harnesses and the seed writer agree on: the run an endpoint under fuzzing is
// part of, read from a script's configuration byte (fuzz/datagram_script.h), and the channels it
// hears, in the order a script's channel index counts them.

/// The session of the coordinator under fuzzing and of the recorded seed runs.
inline constexpr std::int64_t kFuzzSession = 0x0d1cf022d1cf022dLL;

/// A script's configuration byte:
///   bits 0-1  the run: 0 lockstep, 1 realtime, 2 batch on the clock, 3 batch at once
///   bit 2     the plant's / agent's session given up front (else adopted from the first START)
///   bit 3     the agent's axis (0 or 1)
struct FuzzConfig {
  int variant = 0;
  bool session_given = false;
  int axis = 0;

  static FuzzConfig Of(std::uint8_t byte);
  std::uint8_t byte() const;
};

/// The number of run variants a FuzzConfig names.
inline constexpr int kFuzzVariants = 4;

/// Example 1 (two axes, a = 5) shortened to p = 5 and 3 repetitions, in `variant`'s protocol mode
/// and time scale, with the input influences resolved: short enough that a script can carry a
/// whole repetition. Loaded once per variant. Precondition: variant 0..kFuzzVariants-1.
const Scenario& FuzzScenario(int variant);

/// The channels each endpoint hears, as dlc/protocol/wiring.h subscribes them (the harness checks
/// that each one is delivered to a subscriber, so this list cannot drift from the wiring).
std::vector<std::string> PlantChannels(int num_axes);
std::vector<std::string> AgentChannels(int axis);
std::vector<std::string> CoordinatorChannels(int num_axes);

}  // namespace fuzz
}  // namespace dlc
