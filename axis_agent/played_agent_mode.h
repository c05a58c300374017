#pragma once

#include "axis_agent/agent_mode.h"

namespace dlc {

/// What protocol.mode realtime and batch share on the agent's side: the plant plays a
/// repetition on its own, and its AXIS<i>_HISTORY(n) is what the agent learns from, at once (a
/// played repetition is never run again): y(0..p) and the inputs really applied
/// (AxisLearner::RecordAppliedInput). The report and the memory are saved, then the history is
/// acknowledged with AXIS<i>_INPUT(n, p), and END(n) is answered with the saved report. A
/// repeated history of n - 1 is acknowledged again (the same: duplicate; another: conflicting,
/// what was learned stays). The plant's DONE(n) comes only after every agent acknowledged its
/// history, so it means "every agent has learned n".
class PlayedAgentMode : public AgentMode {
 public:
  Heard OnHistory(const axis_history_t& message) final;
  void OnEndOfLearned() final { core().SendReport(); }
  /// The history learns, so END(n) comes only after n is learned, as END(n - 1).
  void OnEndOfRunning() final;

 protected:
  using AgentMode::AgentMode;
};

}  // namespace dlc
