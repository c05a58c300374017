#include "axis_agent/agent_core.h"

#include <algorithm>
#include <utility>

#include "dlc/common/run_limits.h"
#include "dlc/protocol/refusal.h"
#include "dlc/protocol/report_message.h"

namespace dlc {

AgentCore::AgentCore(AxisLearner learner, OutputKind output, AgentOutbox& outbox,
                     const AgentStore* store, const CoordinatorWatch& coordinator,
                     std::function<void(const std::string&)> note, bool keeps_report_before)
    : learner_(std::move(learner)),
      output_(output),
      outbox_(outbox),
      store_(store),
      coordinator_(coordinator),
      note_(std::move(note)),
      keeps_report_before_(keeps_report_before) {}

const AxisRepetitionReport* AgentCore::SavedReport(int rep) const {
  if (rep == next() - 1 && last_report_ && last_report_->rep == rep) return &*last_report_;
  if (rep == next() - 2 && previous_report_ && previous_report_->rep == rep) {
    return &*previous_report_;
  }
  return nullptr;
}

bool AgentCore::Replays(int rep) const {
  const AxisRepetitionReport* report = SavedReport(rep);
  return report != nullptr && report->input.size() == steps() &&
         report->output.size() == steps() + 1;
}

void AgentCore::Restore(AgentStore::Learned learned,
                        std::optional<AxisRepetitionReport> previous) {
  learner_.Restore(learned.memory);
  restored_session_ = learned.session;
  last_report_ = std::move(learned.report);
  if (keeps_report_before_) previous_report_ = std::move(previous);
}

void AgentCore::Learn(const std::vector<std::int8_t>& held) {
  AxisRepetitionReport report = learner_.FinishRepetition();
  if (std::find(held.begin(), held.end(), 1) != held.end()) report.held = held;
  // Memory and report in one durable write: a memory that says "learned from j" always has
  // j's report beside it.
  if (store_ != nullptr) store_->SaveLearned({learner_.memory(), report, session()});
  if (learner_.identified_last() && note_) note_(learner_.IdentificationLine());
  // Learning that ran past what a double holds: said at once in the report (the coordinator
  // stops the run on it) or, when only the next input overflowed, when the run goes on.
  diverged_ = NonFiniteIn({report});
  if (diverged_.empty()) {
    diverged_ = NonFiniteNextInput(report.rep, report.axis, learner_.memory().input);
  }
  if (keeps_report_before_) previous_report_ = std::move(last_report_);
  last_report_ = std::move(report);
}

void AgentCore::SendInput(int rep, int step, double u, bool restart, std::int64_t answers) {
  axis_input_t input{};
  input.utime = 0;
  input.session = coordinator_.session();
  input.rep = rep;
  input.step = step;
  input.u = u;
  input.restart = restart ? 1 : 0;
  input.answers = answers;
  outbox_.SendInput(input);
}

void AgentCore::SendTable(int rep, const Eigen::VectorXd& u) {
  axis_table_t table{};
  table.utime = 0;
  table.session = coordinator_.session();
  table.rep = rep;
  table.num_inputs = steps();
  table.input.assign(u.data(), u.data() + u.size());
  outbox_.SendTable(table);
}

void AgentCore::SendReport(int rep) {
  outbox_.SendReport(ToMessage(*SavedReport(rep), coordinator_.session()));
}

void AgentCore::SendRefusal(std::int64_t session, int rep, std::int64_t memory_session) {
  const axis_input_t input = RefusalInput(session, rep);
  const axis_report_t report = RefusalReport(
      session, axis(), learner_.memory().completed_repetitions, memory_session);
  for (int copy = 0; copy < kRefusalCopies; ++copy) {
    outbox_.SendInput(input);
    outbox_.SendReport(report);
  }
}

}  // namespace dlc
