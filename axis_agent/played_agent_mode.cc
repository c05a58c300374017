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
  if (const AxisRepetitionReport* saved = core().SavedReport(message.rep)) {
    // Our acknowledgement was lost (or we were restarted after learning, or a resumed
    // coordinator runs a repetition we learned again): the same history again. Another one is a
    // forgery or a broken plant, and what was learned stays.
    const AxisRepetitionReport& r = *saved;
    const std::vector<std::int8_t> none(message.held.size(), 0);
    const bool same = y == r.output && applied == r.input &&
                      message.held == (r.held.empty() ? none : r.held);
    ++(same ? ignored.duplicate : ignored.conflicting);
    core().SendAck(message.rep, message.nonce);
    return Heard::kPlant;
  }
  // A played repetition is never run again, so the history is final: learn from it now, the
  // learned memory on disk before the acknowledgement (realtime: the plant's DONE then means
  // "every agent has learned") and before the report, which goes at END, or at once in batch
  // (what is reported is durable). No outputs file: one durable write.
  for (int k = 0; k <= p; ++k) core().learner().RecordOutput(k, y(k));
  core().learner().RecordAppliedInput(applied);
  core().Learn(message.held);
  // The acknowledgement last: it only stops the plant's resending.
  OnLearned(message.rep);
  core().SendAck(message.rep, message.nonce);
  return Heard::kLearned;
}

void PlayedAgentMode::OnEndOfRunning() {
  // Realtime: cannot happen, DONE needs our history's ack. Batch: the history was lost, and the
  // report goes once it is learned from.
  ++core().ignored().out_of_range;
}

}  // namespace dlc
