#pragma once

#include <string>
#include <vector>

namespace dlc {

/// How the plant and the agents exchange a repetition (scenario key `protocol.mode`).
enum class ProtocolMode {
  /// The plant waits for every axis's input before each step: latency and loss only slow a run
  /// down; results equal the in-process study's.
  kLockstep,
  /// The plant steps on its own clock, one sample every T * time_scale; an input that has not
  /// arrived by its sample's deadline is replaced by the previous sample's (held) and counted as
  /// a miss. After the repetition each agent gets what was really applied and learns from that.
  kRealtime,
  /// Each agent sends its whole input table before a repetition; the plant plays it (on its
  /// clock, or at once with time_scale 0) and sends back the whole history. No per-sample
  /// traffic: results equal the in-process study's, latency costs one round trip.
  kBatch,
};

/// Every mode, in the order above.
const std::vector<ProtocolMode>& ProtocolModes();
/// Their names ("lockstep", "realtime", "batch"): what ToString() gives and the scenario takes.
std::vector<std::string> ProtocolModeNames();
/// One of ProtocolModeNames(); throws std::invalid_argument naming them otherwise.
ProtocolMode ParseProtocolMode(const std::string& name);
/// The mode's name, one of ProtocolModeNames().
std::string ToString(ProtocolMode mode);

/// The scenario's `protocol` section.
struct ProtocolSpec {
  ProtocolMode mode = ProtocolMode::kLockstep;  ///< protocol.mode
  /// The plant's wall-clock period is T * time_scale (1: real speed, 0.1: ten times faster).
  /// realtime needs > 0; batch plays as fast as it can with 0; lockstep has no clock.
  double time_scale = 1.0;

  /// Whether the plant steps on a clock (realtime, and batch with time_scale > 0).
  bool clocked() const {
    return mode == ProtocolMode::kRealtime || (mode == ProtocolMode::kBatch && time_scale > 0.0);
  }
};

}  // namespace dlc
