#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "dlc/learning/agent_store.h"
#include "dlc/learning/axis_learner.h"
#include "dlc/common/axis_report.h"
#include "dlc/common/output_kind.h"
#include "dlc/protocol/coordinator_watch.h"
#include "dlc/protocol/outboxes.h"
#include "dlc/protocol/protocol_counters.h"

namespace dlc {

/// What every protocol mode of an axis agent works on (AgentMode), owned by AgentEndpoint: the
/// learner (n = its next repetition), the report of the repetition it learned last, the
/// --memory folder both are saved in, the agent's replies in the run's session, and the
/// counters of what it ignored. It keeps no stage: AgentEndpoint does
/// (docs/architecture.md#the-agents-state-machine).
class AgentCore {
 public:
  /// `store` may be null (nothing is saved); `coordinator` gives the session of every reply.
  /// Both must outlive this. `note` (may be empty) takes the lines the learner has to say (its
  /// identified C_iB_i and gain, AxisLearner::IdentificationLine()) when it says them.
  /// `keeps_report_before`: the report of n - 2 is kept beside that of n - 1 (realtime and
  /// batch, whose agents learn without the coordinator: docs/protocol.md §7.5); lock-step
  /// keeps only n - 1.
  AgentCore(AxisLearner learner, OutputKind output, AgentOutbox& outbox, const AgentStore* store,
            const CoordinatorWatch& coordinator,
            std::function<void(const std::string&)> note = {}, bool keeps_report_before = false);

  AxisLearner& learner() { return learner_; }
  const AxisLearner& learner() const { return learner_; }
  /// The learner's next repetition, n = completed + 1.
  int next() const { return learner_.next_repetition(); }
  /// p: samples 0..p per repetition, inputs 0..p-1.
  int steps() const { return learner_.steps(); }
  int axis() const { return learner_.axis(); }
  OutputKind output() const { return output_; }
  const AgentStore* store() const { return store_; }

  /// The saved report of `rep` when it is n - 1 (learned last) or n - 2 (the one before, kept
  /// for a coordinator whose journal lost it to a power cut: docs/protocol.md §7.5); nullptr
  /// otherwise.
  const AxisRepetitionReport* SavedReport(int rep) const;
  /// True when SavedReport(rep) is here with its input and samples whole: that repetition, run
  /// or played again, is answered from the report's input.
  bool Replays(int rep) const;
  /// True when SavedReport(rep) is here: a history of it is one already learned from.
  bool HasSavedReport(int rep) const { return SavedReport(rep) != nullptr; }

  /// The memory and report an AgentStore held: the learner resumes after that repetition.
  /// `previous`: the report of the repetition before, when the store held it too.
  void Restore(AgentStore::Learned learned,
               std::optional<AxisRepetitionReport> previous = std::nullopt);
  /// Something of the run of `session` was restored from the store besides Restore()'s (a
  /// lock-step agent's saved outputs).
  void RestoredFrom(std::int64_t session) { restored_session_ = session; }
  /// The session of the run what was restored from the store was written in (Restore(),
  /// RestoredFrom()); nullopt when nothing was. Of another session than the run's, the folder is
  /// another run's memory (AgentEndpoint refuses the run).
  const std::optional<std::int64_t>& restored_session() const { return restored_session_; }
  /// The run's session (0 before it is known): the one every reply and every saved record is of.
  std::int64_t session() const { return coordinator_.session(); }
  /// Learns from the recorded repetition n (n becomes n + 1); saves memory and report in one
  /// durable write. `held`: which inputs the plant held (realtime), or empty. Precondition:
  /// learner().has_all_outputs().
  void Learn(const std::vector<std::int8_t>& held);
  /// Why the last learning diverged (a number not finite in its report or its next input), or
  /// empty.
  const std::string& diverged() const { return diverged_; }

  /// AXIS<i>_INPUT(rep, step, u); `answers`: the nonce of the output or history it replies to.
  void SendInput(int rep, int step, double u, bool restart, std::int64_t answers);
  /// The acknowledgement AXIS<i>_INPUT(rep, p): y(0..p) of `rep` (or its history) is in.
  void SendAck(int rep, std::int64_t answers) { SendInput(rep, steps(), 0.0, false, answers); }
  /// AXIS<i>_TABLE(rep): u(0..p-1).
  void SendTable(int rep, const Eigen::VectorXd& u);
  /// AXIS<i>_REPORT of repetition `rep`. Precondition: SavedReport(rep).
  void SendReport(int rep);
  /// The refusal of the run of `session` at repetition `rep` (dlc/protocol/refusal.h), to the
  /// plant and the coordinator, kRefusalCopies times; `memory_session` (RefusalReport): the
  /// session of another run whose memory this agent holds, or 0.
  void SendRefusal(std::int64_t session, int rep, std::int64_t memory_session = 0);

  IgnoredMessages& ignored() { return ignored_; }
  const IgnoredMessages& ignored() const { return ignored_; }
  /// A restart = 1 input was sent (lock-step: outputs before this one are missing).
  void CountRestartRequest() { ++restart_requests_; }
  std::int64_t restart_requests() const { return restart_requests_; }

 private:
  AxisLearner learner_;
  OutputKind output_;
  AgentOutbox& outbox_;
  const AgentStore* store_;
  const CoordinatorWatch& coordinator_;
  std::function<void(const std::string&)> note_;
  std::optional<AxisRepetitionReport> last_report_;
  bool keeps_report_before_;
  std::optional<AxisRepetitionReport> previous_report_;  // of last_report_->rep - 1
  std::optional<std::int64_t> restored_session_;
  std::string diverged_;
  IgnoredMessages ignored_;
  std::int64_t restart_requests_ = 0;
};

}  // namespace dlc
