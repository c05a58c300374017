#include "axis_agent/lockstep_agent_mode.h"

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "dlc/protocol/channels.h"

namespace dlc {

LockstepAgentMode::LockstepAgentMode(AgentCore& core, Duration peer_timeout)
    : AgentMode(core),
      peer_timeout_(peer_timeout),
      y_(Eigen::VectorXd::Zero(core.steps() + 1)),
      recorded_(core.steps() + 1, false) {
  const AgentStore* store = core.store();
  if (store == nullptr) return;
  const int p = core.steps();
  const std::optional<AgentStore::Outputs> saved = store->LoadOutputs();
  if (!saved || saved->rep != core.next()) return;
  if (saved->y.size() != p + 1) {
    throw std::runtime_error(store->dir() + ": saved outputs have " +
                             std::to_string(saved->y.size()) + " samples, expected " +
                             std::to_string(p + 1) + "; use a fresh --memory folder");
  }
  y_ = saved->y;
  core.RestoredFrom(saved->session);
  for (int k = 0; k <= p; ++k) {
    core.learner().RecordOutput(k, y_(k));
    Record(k);
  }
  saved_outputs_rep_ = saved->rep;
}

void LockstepAgentMode::OnOutput(const axis_output_t& message) {
  const int k = message.step;
  const double y = SelectOutput(JointMeasurement{message.position, message.velocity},
                                core().output());
  if (message.rep < core().next()) {
    Replay(message.rep, k, y, message.nonce);
    return;
  }
  if (!has_outputs_before(k)) {
    core().CountRestartRequest();
    core().SendInput(message.rep, k, 0.0, /*restart=*/true, message.nonce);
    return;
  }
  IgnoredMessages& ignored = core().ignored();
  if (recorded_[k]) {
    // A retransmission, or the plant running the repetition again for another agent: either
    // way the same value (the plant is deterministic). A different one is a forgery or a
    // broken plant; the first stays, so that no message can rewrite a recorded sample.
    ++(y == y_(k) ? ignored.duplicate : ignored.conflicting);
  } else {
    core().learner().RecordOutput(k, y);
    y_(k) = y;
    Record(k);
  }
  if (k < core().steps()) {
    core().SendInput(message.rep, k, core().learner().Input(k), false, message.nonce);
    return;
  }
  SaveOutputsThenAck(message.rep, message.nonce);
}

void LockstepAgentMode::Replay(int rep, int k, double y, std::int64_t nonce) {
  // Every process was restarted after we learned `rep` but before the coordinator's journal
  // held it. The plant gets what it got the first time (the saved report's input, then the
  // ack), so that every agent can end it again.
  const AxisRepetitionReport& learned = *core().SavedReport(rep);
  IgnoredMessages& ignored = core().ignored();
  ++(y == learned.output(k) ? ignored.duplicate : ignored.conflicting);
  core().SendInput(rep, k, k < core().steps() ? learned.input(k) : 0.0, false, nonce);
}

void LockstepAgentMode::SaveOutputsThenAck(int rep, std::int64_t answers) {
  // The ack of the last sample tells the plant "I can learn from this repetition": make that
  // true across a restart before saying it.
  if (core().store() != nullptr && saved_outputs_rep_ != rep) {
    core().store()->SaveOutputs(AgentStore::Outputs{rep, y_, core().session()});
  }
  saved_outputs_rep_ = rep;
  core().SendAck(rep, answers);
}

AgentMode::Heard LockstepAgentMode::OnHistory(const axis_history_t&) {
  ++core().ignored().out_of_range;  // a lock-step plant sends no histories
  return Heard::kIgnored;
}

void LockstepAgentMode::OnEndOfLearned(int rep) {
  ++core().ignored().duplicate;  // the coordinator lacks our report: answered again
  core().SendReport(rep);
}

void LockstepAgentMode::OnEndOfRunning() {
  if (!core().learner().has_all_outputs()) {
    ++core().ignored().out_of_range;  // cannot happen in the protocol: DONE needs our ack
    return;
  }
  core().Learn({});
  std::fill(recorded_.begin(), recorded_.end(), false);
  recorded_prefix_ = 0;
  core().SendReport(core().next() - 1);
}

std::string LockstepAgentMode::PlantChannels() const { return AxisOutputChannel(core().axis()); }

void LockstepAgentMode::Record(int k) {
  recorded_[k] = true;
  while (recorded_prefix_ < static_cast<int>(recorded_.size()) && recorded_[recorded_prefix_]) {
    ++recorded_prefix_;
  }
}

bool LockstepAgentMode::has_outputs_before(int k) const { return recorded_prefix_ >= k; }

}  // namespace dlc
