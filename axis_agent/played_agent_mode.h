#pragma once

#include "axis_agent/agent_mode.h"

namespace dlc {

/// What protocol.mode realtime and batch share on the agent's side: the plant plays a
/// repetition on its own, and its AXIS<i>_HISTORY(n) is what the agent learns from, at once (a
/// played repetition is never run again): y(0..p) and the inputs really applied
/// (AxisLearner::RecordAppliedInput). The report and the memory are saved, then the history is
/// acknowledged with AXIS<i>_INPUT(n, p), and END(n) is answered with the saved report; in
/// batch the report goes at once too, with the next table, just before the acknowledgement
/// (OnLearned; docs/protocol.md §7.4): the coordinator needs no END then. A repeated history of n - 1 is acknowledged again (the same:
/// duplicate; another: conflicting, what was learned stays). In realtime the plant's DONE(n)
/// comes only after every agent acknowledged its history, so it means "every agent has learned
/// n"; in batch the coordinator's next START means it (it has every report).
class PlayedAgentMode : public AgentMode {
 public:
  Heard OnHistory(const axis_history_t& message) final;
  void OnEndOfLearned(int rep) final { core().SendReport(rep); }
  /// The history learns, so END(n) comes only after n is learned, as END(n - 1).
  void OnEndOfRunning() final;

 protected:
  explicit PlayedAgentMode(AgentCore& core) : AgentMode(core) {}

  /// Once n is learned (its memory on disk), before its history is acknowledged: what goes on
  /// the critical path of the next repetition. Realtime: nothing (the report waits for END).
  virtual void OnLearned(int /*rep*/) {}
};

}  // namespace dlc
