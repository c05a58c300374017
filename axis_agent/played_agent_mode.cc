#include "axis_agent/played_agent_mode.h"

#include <algorithm>
#include <vector>

#include <Eigen/Dense>

namespace dlc {

AgentMode::Heard PlayedAgentMode::OnHistory(const axis_history_t& message) {
  const int p = core().steps();
  const auto samples = static_cast<std::size_t>(p) + 1;
  IgnoredMessages& ignored = core().ignored();
  if (message.rep > core().next() || message.num_samples != p + 1 || message.num_inputs != p ||
      message.position.size() != samples || message.velocity.size() != samples ||
      message.input.size() != samples - 1 || message.held.size() != samples - 1) {
    ++ignored.out_of_range;
    return Heard::kIgnored;
  }
  Eigen::VectorXd y(p + 1);
  for (int k = 0; k <= p; ++k) {
    y(k) = SelectOutput(JointMeasurement{message.position[k], message.velocity[k]},
                        core().output());
  }
  const Eigen::Map<const Eigen::VectorXd> applied(message.input.data(), p);
  const bool flags = std::all_of(message.held.begin(), message.held.end(),
                                 [](std::int8_t h) { return h == 0 || h == 1; });
  // As for a per-sample output: nothing non-finite is learned from, or counts as the plant.
  if (!y.allFinite() || !applied.allFinite() || !flags) {
    ++ignored.rejected;
    return Heard::kIgnored;
  }
  if (core().LearnedLast(message.rep)) {
    // Our acknowledgement was lost (or we were restarted after learning): the same history
    // again. Another one is a forgery or a broken plant, and what was learned stays.
    const AxisRepetitionReport& r = *core().last_report();
    const std::vector<std::int8_t> none(message.held.size(), 0);
    const bool same = y == r.output && applied == r.input &&
                      message.held == (r.held.empty() ? none : r.held);
    ++(same ? ignored.duplicate : ignored.conflicting);
    core().SendAck(message.rep, message.nonce);
    return Heard::kPlant;
  }
  // A played repetition is never run again, so the history is final: learn from it now, the
  // learned memory on disk before the acknowledgement (the plant's DONE then means "every
  // agent has learned"), and the report goes at END. No outputs file: one durable write.
  for (int k = 0; k <= p; ++k) core().learner().RecordOutput(k, y(k));
  core().learner().RecordAppliedInput(applied);
  core().Learn(message.held);
  core().SendAck(message.rep, message.nonce);
  return Heard::kLearned;
}

void PlayedAgentMode::OnEndOfRunning() {
  ++core().ignored().out_of_range;  // cannot happen in the protocol: DONE needs our history's ack
}

}  // namespace dlc
