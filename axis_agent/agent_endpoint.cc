#include "axis_agent/agent_endpoint.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "dlc/protocol/admission.h"
#include "dlc/protocol/refusal.h"
#include "dlc/protocol/report_message.h"
#include "dlc/common/run_limits.h"
#include "dlc/common/text_format.h"
#include "dlc/protocol/channels.h"

namespace dlc {

AgentEndpoint::AgentEndpoint(AxisLearner learner, OutputKind output, Outbox& outbox,
                             const AgentStore* store, Options options, TimePoint now)
    : learner_(std::move(learner)),
      output_(output),
      outbox_(outbox),
      store_(store),
      options_(std::move(options)),
      steps_(learner_.steps()),
      y_(Eigen::VectorXd::Zero(steps_ + 1)),
      recorded_(steps_ + 1, false),
      coordinator_(RepetitionChannel(), options_.peer_timeout, now),
      plant_heard_(now) {
  if (!(options_.sample_time > 0.0)) {
    throw std::invalid_argument("agent endpoint: Options::sample_time must be > 0 (the T of "
                                "the agent's configuration)");
  }
  if (options_.session != 0) coordinator_.Pin(options_.session);
  if (store_ == nullptr) return;
  if (std::optional<AgentStore::Learned> learned = store_->LoadLearned(&damaged_slot_)) {
    learner_.Restore(learned->memory);
    last_report_ = std::move(learned->report);
    if (!damaged_slot_.path.empty()) {
      const int n = learned->memory.completed_repetitions;
      resume_note_ = damaged_slot_.path + " is damaged (" + damaged_slot_.problem +
                     "): resuming from the other memory slot, " + std::to_string(n) +
                     " repetition" + (n == 1 ? "" : "s") + " learned (if the damaged slot held "
                     "a newer one, that one is lost)";
    }
  }
  const int next = learner_.next_repetition();
  if (std::optional<AgentStore::Outputs> saved = store_->LoadOutputs()) {
    if (saved->rep == next) {
      if (saved->y.size() != steps_ + 1) {
        throw std::runtime_error(store_->dir() + ": saved outputs have " +
                                 std::to_string(saved->y.size()) + " samples, expected " +
                                 std::to_string(steps_ + 1) + "; use a fresh --memory folder");
      }
      y_ = saved->y;
      for (int k = 0; k <= steps_; ++k) {
        learner_.RecordOutput(k, y_(k));
        recorded_[k] = true;
      }
      saved_outputs_rep_ = next;
    }
  }
}

void AgentEndpoint::OnRepetition(const repetition_t& message, TimePoint now) {
  if (finished()) return;
  const bool opens = message.phase == repetition_t::START || message.phase == repetition_t::END;
  if (!AdmitRepetition(coordinator_, message, opens, now, ignored_)) return;
  const int next = learner_.next_repetition();
  switch (message.phase) {
    case repetition_t::START:
      if (const RunShape ours{steps_, options_.sample_time, options_.protocol.mode};
          !FitsRun(message, ours)) {
        Refuse(RunMismatch(message, ours, "this agent's configuration"), message.rep);
        return;
      }
      if (!diverged_.empty() && message.rep == next) {
        // The coordinator took our last report, but the input it would play is not a number.
        Fail("stopped at " + diverged_);
        return;
      }
      if (message.rep != coordinator_start_rep_) {
        coordinator_start_rep_ = message.rep;
        plant_heard_ = now;  // the plant's outputs for this repetition are due from now on
      }
      if (message.rep < next) {
        ++ignored_.stale;
      } else if (message.rep > next) {
        ++ignored_.out_of_range;
      }
      CheckMemoryFitsTheRun(message.rep, now);
      // Batch: the table goes with every START of n until n's history is in (a lost table,
      // or a plant that heard START after it, gets the next one).
      if (options_.protocol.mode == ProtocolMode::kBatch && !finished()) {
        if (message.rep == next) {
          SendTable(next, learner_.memory().input);
        } else if (Replays(message.rep)) {
          // A plant restarted after we learned from its history, before every agent had: it
          // plays the repetition again, with the table it played (our saved report's input).
          SendTable(message.rep, last_report_->input);
        }
      }
      break;
    case repetition_t::END:
      coordinator_start_rep_ = 0;
      if (message.rep == next - 1 && last_report_) {
        // Lock-step: answered again, the coordinator lacks our report. Realtime and batch:
        // the answer (the agent learned when the history came).
        if (options_.protocol.mode == ProtocolMode::kLockstep) ++ignored_.duplicate;
        SendReport();
      } else if (message.rep == next) {
        if (learner_.has_all_outputs()) {
          FinishRepetition();
        } else {
          ++ignored_.out_of_range;  // cannot happen in the protocol: DONE needs our ack
        }
      } else if (message.rep < next) {
        ++ignored_.stale;
      } else {
        ++ignored_.out_of_range;
      }
      break;
    case repetition_t::STOP:
      stopped_ = true;
      break;
    case repetition_t::ABORT:
      Fail(DescribeAbort(message.rep));
      break;
    default:
      ++ignored_.out_of_range;
  }
}

void AgentEndpoint::OnOutput(const axis_output_t& message, TimePoint now) {
  if (finished()) return;
  if (!AdmitSession(coordinator_, message.session, ignored_)) return;
  const int next = learner_.next_repetition();
  const bool replayed = options_.protocol.mode != ProtocolMode::kBatch && Replays(message.rep);
  if (message.rep < next && !replayed) {
    ++ignored_.stale;
    return;
  }
  if (message.rep > next || message.step < 0 || message.step > steps_) {
    ++ignored_.out_of_range;
    return;
  }
  // Before the plant counts as heard: one NaN learned from would stay in the memory for good.
  // The velocity is NaN when the plant has none, which matters only when it is learned.
  if (!std::isfinite(message.position) ||
      (output_ == OutputKind::kVelocity && !std::isfinite(message.velocity))) {
    ++ignored_.rejected;
    return;
  }
  plant_heard_ = now;
  const int k = message.step;
  if (options_.protocol.mode == ProtocolMode::kRealtime) {
    // The plant holds what does not come in time: answer at once, from memory; the history
    // says afterwards what really happened.
    // A repetition played again by a restarted plant (we learned from the dead plant's
    // history) gets the input applied the first time, our saved report's.
    if (k < steps_) {
      SendInput(message.rep, k, replayed ? last_report_->input(k) : learner_.Input(k), false,
                message.nonce);
    }
    return;
  }
  if (options_.protocol.mode == ProtocolMode::kBatch) {
    ++ignored_.out_of_range;  // a batch plant sends no per-sample outputs
    return;
  }
  const double y = SelectOutput(JointMeasurement{message.position, message.velocity}, output_);
  if (replayed) {
    // The plant runs the repetition we learned last again: every process was restarted after
    // we learned it but before the coordinator's journal held it. It gets what it got the first
    // time (the saved report's input, then the ack), so that every agent can end it again.
    ++(y == last_report_->output(k) ? ignored_.duplicate : ignored_.conflicting);
    SendInput(message.rep, k, k < steps_ ? last_report_->input(k) : 0.0, false, message.nonce);
    return;
  }
  if (!has_outputs_before(k)) {
    ++restart_requests_;
    SendInput(message.rep, k, 0.0, /*restart=*/true, message.nonce);
    return;
  }
  if (recorded_[k]) {
    // A retransmission, or the plant running the repetition again for another agent: either
    // way the same value (the plant is deterministic). A different one is a forgery or a
    // broken plant; the first stays, so that no message can rewrite a recorded sample.
    ++(y == y_(k) ? ignored_.duplicate : ignored_.conflicting);
  } else {
    learner_.RecordOutput(k, y);
    y_(k) = y;
    recorded_[k] = true;
  }
  if (k < steps_) {
    SendInput(message.rep, k, learner_.Input(k), false, message.nonce);
    return;
  }
  SaveOutputsThenAck(message.rep, message.nonce);
}

void AgentEndpoint::OnHistory(const axis_history_t& message, TimePoint now) {
  if (finished()) return;
  if (!AdmitSession(coordinator_, message.session, ignored_)) return;
  const int next = learner_.next_repetition();
  const bool learned = message.rep == next - 1 && last_report_ && last_report_->rep == message.rep;
  if (message.rep < next && !learned) {
    ++ignored_.stale;
    return;
  }
  const auto samples = static_cast<std::size_t>(steps_) + 1;
  if (options_.protocol.mode == ProtocolMode::kLockstep || message.rep > next ||
      message.num_samples != steps_ + 1 || message.num_inputs != steps_ ||
      message.position.size() != samples || message.velocity.size() != samples ||
      message.input.size() != samples - 1 || message.held.size() != samples - 1) {
    ++ignored_.out_of_range;
    return;
  }
  Eigen::VectorXd y(steps_ + 1);
  for (int k = 0; k <= steps_; ++k) {
    y(k) = SelectOutput(JointMeasurement{message.position[k], message.velocity[k]}, output_);
  }
  const Eigen::Map<const Eigen::VectorXd> applied(message.input.data(), steps_);
  const bool flags = std::all_of(message.held.begin(), message.held.end(),
                                 [](std::int8_t h) { return h == 0 || h == 1; });
  // As for a per-sample output: nothing non-finite is learned from, or counts as the plant.
  if (!y.allFinite() || !applied.allFinite() || !flags) {
    ++ignored_.rejected;
    return;
  }
  plant_heard_ = now;
  if (learned) {
    // Our acknowledgement was lost (or we were restarted after learning): the same history
    // again. Another one is a forgery or a broken plant, and what was learned stays.
    const AxisRepetitionReport& r = *last_report_;
    const std::vector<std::int8_t> none(message.held.size(), 0);
    const bool same = y == r.output && applied == r.input &&
                      message.held == (r.held.empty() ? none : r.held);
    ++(same ? ignored_.duplicate : ignored_.conflicting);
    SendInput(message.rep, steps_, 0.0, false, message.nonce);
    return;
  }
  // A played repetition is never run again, so the history is final: learn from it now, the
  // learned memory on disk before the acknowledgement (the plant's DONE then means "every
  // agent has learned"), and the report goes at END. No outputs file: one durable write.
  for (int k = 0; k <= steps_; ++k) learner_.RecordOutput(k, y(k));
  learner_.RecordAppliedInput(applied);
  held_ = message.held;
  Learn();
  SendInput(message.rep, steps_, 0.0, false, message.nonce);
}

void AgentEndpoint::SaveOutputsThenAck(int rep, std::int64_t answers) {
  // The ack of the last sample tells the plant "I can learn from this repetition": make that
  // true across a restart before saying it.
  if (store_ != nullptr && saved_outputs_rep_ != rep) {
    store_->SaveOutputs(AgentStore::Outputs{rep, y_});
  }
  saved_outputs_rep_ = rep;
  SendInput(rep, steps_, 0.0, false, answers);
}

AgentEndpoint::Duration AgentEndpoint::plant_timeout() const {
  if (options_.protocol.mode != ProtocolMode::kBatch) return options_.peer_timeout;
  return options_.peer_timeout +
         std::chrono::duration_cast<Duration>(std::chrono::duration<double>(
             steps_ * options_.sample_time * options_.protocol.time_scale));
}

void AgentEndpoint::OnTimer(TimePoint now) {
  if (finished()) return;
  const std::string silence = coordinator_.Silence(now);
  if (!silence.empty()) {
    Fail(silence);
  } else if (coordinator_.bound() && coordinator_start_rep_ == learner_.next_repetition() &&
             now - plant_heard_ >= plant_timeout()) {
    const int axis = learner_.axis();
    Fail("no message on " +
         (options_.protocol.mode == ProtocolMode::kLockstep
              ? AxisOutputChannel(axis)
              : options_.protocol.mode == ProtocolMode::kBatch
                    ? AxisHistoryChannel(axis)
                    : AxisOutputChannel(axis) + " or " + AxisHistoryChannel(axis)) +
         " for rep " + std::to_string(coordinator_start_rep_) + " within " +
         FormatSeconds(plant_timeout()) + ": is plant_server running?");
  }
}

AgentEndpoint::TimePoint AgentEndpoint::next_deadline() const {
  TimePoint deadline = coordinator_.deadline();
  if (coordinator_.bound() && coordinator_start_rep_ == learner_.next_repetition()) {
    deadline = std::min(deadline, plant_heard_ + plant_timeout());
  }
  return deadline;
}

void AgentEndpoint::CheckMemoryFitsTheRun(int coordinator_rep, TimePoint now) {
  // While the coordinator runs rep j, every agent has learned j - 1 or j (the coordinator moves
  // on only with every report), so j is next or next - 1. Anything else, said again for longer
  // than a delayed copy could explain, is a memory of another run (or one lost on a restart).
  const int next = learner_.next_repetition();
  const bool fits = coordinator_rep < 1 || coordinator_rep == next || coordinator_rep == next - 1;
  if (fits) {
    unfit_since_.reset();
    return;
  }
  if (!unfit_since_) unfit_since_ = now;
  if (now - *unfit_since_ < kUnfitMemoryGrace) return;
  const int learned = learner_.memory().completed_repetitions;
  const std::string where = store_ != nullptr ? store_->dir() : std::string("(no --memory)");
  Refuse("the run is at repetition " + std::to_string(coordinator_rep) + " but this agent's " +
             "memory " + where + " has learned " + std::to_string(learned) + " repetition" +
             (learned == 1 ? "" : "s") + ": " +
             (coordinator_rep < next ? "it is another run's memory; give a fresh --memory "
                                       "folder (or delete " + where + ")"
              : !damaged_slot_.path.empty()
                  ? "it lost what it learned since: its newest memory slot " + damaged_slot_.path +
                        " is damaged (" + damaged_slot_.problem + ") and the older slot was "
                        "loaded; the run cannot go on without it: start it afresh (fresh "
                        "--memory and --out)"
                  : "it lost what it learned (restarted without its --memory folder?); restart "
                    "the run"),
         coordinator_rep);
}

bool AgentEndpoint::has_outputs_before(int k) const {
  return std::all_of(recorded_.begin(), recorded_.begin() + k, [](bool r) { return r; });
}

void AgentEndpoint::FinishRepetition() {
  Learn();
  SendReport();
}

void AgentEndpoint::Learn() {
  AxisRepetitionReport report = learner_.FinishRepetition();
  if (std::find(held_.begin(), held_.end(), 1) != held_.end()) report.held = held_;
  held_.clear();
  // Memory and report in one durable write: a memory that says "learned from j" always has
  // j's report beside it.
  if (store_ != nullptr) store_->SaveLearned({learner_.memory(), report});
  // Learning that ran past what a double holds: said at once in the report (the coordinator
  // stops the run on it) or, when only the next input overflowed, when the run goes on.
  diverged_ = NonFiniteIn({report});
  if (diverged_.empty()) {
    diverged_ = NonFiniteNextInput(report.rep, report.axis, learner_.memory().input);
  }
  last_report_ = std::move(report);
  std::fill(recorded_.begin(), recorded_.end(), false);
}

void AgentEndpoint::SendReport() { outbox_.SendReport(ToMessage(*last_report_, coordinator_.session())); }

void AgentEndpoint::SendInput(int rep, int step, double u, bool restart, std::int64_t answers) {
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

bool AgentEndpoint::Replays(int rep) const {
  return rep == learner_.next_repetition() - 1 && last_report_ && last_report_->rep == rep &&
         last_report_->input.size() == steps_ && last_report_->output.size() == steps_ + 1;
}

void AgentEndpoint::SendTable(int rep, const Eigen::VectorXd& u) {
  axis_table_t table{};
  table.utime = 0;
  table.session = coordinator_.session();
  table.rep = rep;
  table.num_inputs = steps_;
  table.input.assign(u.data(), u.data() + u.size());
  outbox_.SendTable(table);
}

void AgentEndpoint::Fail(const std::string& why) {
  failure_ = "axis_agent " + std::to_string(learner_.axis()) + ": " + why;
}

void AgentEndpoint::Refuse(const std::string& why, int rep) {
  Fail(why);
  const int64_t session = coordinator_.session();
  const axis_input_t input = RefusalInput(session, rep);
  const axis_report_t report =
      RefusalReport(session, learner_.axis(), learner_.memory().completed_repetitions);
  for (int copy = 0; copy < kRefusalCopies; ++copy) {
    outbox_.SendInput(input);
    outbox_.SendReport(report);
  }
}

std::string AgentEndpoint::Summary() const {
  return "axis_agent " + std::to_string(learner_.axis()) + ": session " +
         std::to_string(coordinator_.session()) + ", repetitions learned " +
         std::to_string(learner_.memory().completed_repetitions) + ", " + ignored_.ToString() +
         ", restart requests " + std::to_string(restart_requests_);
}

}  // namespace dlc
