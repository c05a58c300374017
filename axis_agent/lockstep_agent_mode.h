#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "axis_agent/agent_mode.h"

namespace dlc {

/// protocol.mode lockstep on the agent's side: the plant steps only when every axis answered.
/// With n = AgentCore::next():
///
///   OUTPUT(n, k): record y(k), answer u(k); at k = p first save y(0..p) (AgentStore outputs
///        file), then answer with the ack. A duplicate is answered again with the same input
///        (the first value recorded is kept; another value is counted as conflicting).
///   OUTPUT(n, k) while some y(0..k-1) is missing (the agent was restarted in the middle of n):
///        answered with restart = 1; the plant runs n again from step 0, with the same input
///        (the saved memory's), so the re-run reproduces the same samples.
///   OUTPUT(n - 1, k): the replay of the repetition learned last (every process was killed after
///        the agents learned it, before the coordinator's journal held it, so the coordinator
///        resumes at it): answered with the saved report's u(k), at k = p with the ack, nothing
///        recorded (the same y(k): duplicate; another: conflicting).
///   END(n) with y(0..p) recorded: learn once, save, REPORT(n). END(n - 1): the saved report.
///   HISTORY: not of this mode (out of range).
///
/// Because the plant reports DONE(n) only after every agent acked step p, and an ack is sent
/// only after y(0..p) is on disk, every agent can learn from a repetition the coordinator ends,
/// even one restarted after its ack: no agent learns from a repetition another agent has to
/// run again.
class LockstepAgentMode final : public AgentMode {
 public:
  /// Resumes the outputs of n that core.store() saved before its ack (the agent was restarted
  /// after it): they are recorded again. Throws std::runtime_error when they do not fit p.
  LockstepAgentMode(AgentCore& core, Duration peer_timeout);

  void OnStart(int) override {}
  bool AnswersOutputsOf(int rep) const override { return core().Replays(rep); }
  void OnOutput(const axis_output_t& message) override;
  Heard OnHistory(const axis_history_t&) override;
  void OnEndOfLearned(int rep) override;
  void OnEndOfRunning() override;
  Duration plant_timeout() const override { return peer_timeout_; }
  std::string PlantChannels() const override;

 private:
  // True when y(0..k-1) are all recorded: O(1), asked at every sample.
  bool has_outputs_before(int k) const;
  // Marks y(k) recorded and moves recorded_prefix_ past every recorded sample from it on.
  void Record(int k);
  // The plant runs the repetition learned last again: what it got the first time.
  void Replay(int rep, int k, double y, std::int64_t nonce);
  // y(0..p) of `rep` is on disk before its ack says so.
  void SaveOutputsThenAck(int rep, std::int64_t answers);

  Duration peer_timeout_;
  Eigen::VectorXd y_;  // y(k) of n, as recorded
  std::vector<bool> recorded_;
  int recorded_prefix_ = 0;  // y(0..recorded_prefix_ - 1) are recorded; y(recorded_prefix_) is not
  int saved_outputs_rep_ = 0;  // the repetition whose y(0..p) is on disk
};

}  // namespace dlc
