#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "axis_agent/agent_core.h"
#include "dlc/common/protocol_mode.h"
#include "dlc/protocol/protocol_counters.h"
#include "dlc/axis_history_t.hpp"
#include "dlc/axis_output_t.hpp"

namespace dlc {

/// What differs between protocol.mode lockstep, realtime and batch on an axis agent's side:
/// how it answers a START, the plant's per-sample outputs and histories, and an END, and how
/// long the plant may be silent. AgentEndpoint admits each message (session; the repetition
/// against n = AgentCore::next(); the step; finite numbers), keeps the stage and calls these;
/// the mode object answers through its AgentCore. One per mode: LockstepAgentMode,
/// RealtimeAgentMode, BatchAgentMode (docs/architecture.md#the-agents-state-machine).
class AgentMode {
 public:
  using Duration = ProtocolClock::duration;

  /// What a history was to the agent (AgentEndpoint moves its stage on kLearned).
  enum class Heard {
    kIgnored,  ///< counted in AgentCore::ignored(), not a sign of the plant
    kPlant,    ///< the plant's (its timer starts again), nothing learned
    kLearned,  ///< the plant's, and repetition n learned from it: n is now n + 1
  };

  virtual ~AgentMode() = default;
  AgentMode(const AgentMode&) = delete;
  AgentMode& operator=(const AgentMode&) = delete;

  /// START(rep) of the run (p, T and mode fit), with rep = n or a repetition the memory may
  /// be at (n - 1, or one not refused yet).
  virtual void OnStart(int rep) = 0;
  /// True when an output of `rep` < n is answered (the repetition learned last, run again),
  /// not counted as stale.
  virtual bool AnswersOutputsOf(int rep) const = 0;
  /// AXIS<i>_OUTPUT(rep, k), admitted: rep = n or AnswersOutputsOf(rep), 0 <= k <= p, the
  /// measurement finite. The plant counts as heard.
  virtual void OnOutput(const axis_output_t& message) = 0;
  /// AXIS<i>_HISTORY(rep) of the run's session, with rep >= n or AgentCore::HasSavedReport(rep).
  virtual Heard OnHistory(const axis_history_t& message) = 0;
  /// END(rep) of n - 1 or n - 2 while its report is here (AgentCore::SavedReport): the
  /// coordinator lacks it.
  virtual void OnEndOfLearned(int rep) = 0;
  /// END(n) (the stage is kAwaitingStart already): lock-step learns n here.
  virtual void OnEndOfRunning() = 0;

  /// How long the plant may be silent while the coordinator runs n.
  virtual Duration plant_timeout() const = 0;
  /// The channels the plant speaks on to this agent, named when it is silent.
  virtual std::string PlantChannels() const = 0;

 protected:
  explicit AgentMode(AgentCore& core) : core_(core) {}
  /// What the mode answers through and learns with.
  AgentCore& core() const { return core_; }

 private:
  AgentCore& core_;
};

/// The mode object of `protocol.mode`. `peer_timeout`: how long a peer may be silent;
/// `sample_time`: T [s] (batch adds the playing, p T time_scale, to the plant's timeout).
/// The lock-step one resumes the outputs `core`'s store saved for n (LockstepAgentMode).
std::unique_ptr<AgentMode> MakeAgentMode(const ProtocolSpec& protocol, AgentCore& core,
                                         ProtocolClock::duration peer_timeout,
                                         double sample_time);

}  // namespace dlc
