#include "axis_agent/agent_endpoint.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "dlc/protocol/admission.h"
#include "dlc/protocol/refusal.h"
#include "dlc/common/text_format.h"
#include "dlc/protocol/channels.h"

namespace dlc {

AgentEndpoint::Stage AgentEndpoint::After(Stage stage, Event event) {
  if (stage == Stage::kStopped || stage == Stage::kFailed) return stage;
  if (stage == Stage::kRefusing) {
    // Refused already: it ends once its coordinator is heard (and hears the refusal again), or
    // when none was for the peer timeout.
    return event == Event::kCoordinatorHeard || event == Event::kFailure ? Stage::kFailed : stage;
  }
  switch (event) {
    case Event::kFailure:
      return Stage::kFailed;
    case Event::kRefusal:
      // Refused before any message of the coordinator (at construction, given the session up
      // front): a coordinator started after this agent has not heard it yet.
      return stage == Stage::kAwaitingSession ? Stage::kRefusing : Stage::kFailed;
    case Event::kStop:
      return Stage::kStopped;
    case Event::kCoordinatorHeard:
      return stage == Stage::kAwaitingSession ? Stage::kAwaitingStart : stage;
    case Event::kStartOfNext:
      return stage == Stage::kAwaitingSession ? stage : Stage::kRunning;
    case Event::kStartOfOther:
    case Event::kEnd:
      return stage == Stage::kAwaitingSession ? stage : Stage::kAwaitingStart;
    case Event::kLearned:
      // The coordinator still runs what is now n - 1, until the plant's DONE.
      return stage == Stage::kRunning ? Stage::kAwaitingStart : stage;
  }
  return stage;
}

void AgentEndpoint::TransitionOn(Event event, TimePoint now) {
  const Stage next = After(stage_, event);
  if (next == stage_) return;
  stage_ = next;
  if (stage_ == Stage::kRunning) plant_heard_ = now;  // the plant's messages are due from now on
}

AgentEndpoint::AgentEndpoint(AxisLearner learner, OutputKind output, Outbox& outbox,
                             const AgentStore* store, Options options, TimePoint now)
    : options_(std::move(options)),
      coordinator_(RepetitionChannel(), options_.peer_timeout, now),
      core_(std::move(learner), output, outbox, store, coordinator_, options_.note,
            /*keeps_report_before=*/options_.protocol.mode != ProtocolMode::kLockstep),
      plant_heard_(now) {
  if (!(options_.sample_time > 0.0)) {
    throw std::invalid_argument("agent endpoint: Options::sample_time must be > 0 (the T of "
                                "the agent's configuration)");
  }
  if (options_.session != 0) coordinator_.Pin(options_.session);
  if (store != nullptr) {
    std::optional<AxisRepetitionReport> previous;
    if (std::optional<AgentStore::Learned> learned = store->LoadLearned(&damaged_slot_, &previous)) {
      const int n = learned->memory.completed_repetitions;
      core_.Restore(std::move(*learned), std::move(previous));
      if (!damaged_slot_.path.empty()) {
        resume_note_ = damaged_slot_.path + " is damaged (" + damaged_slot_.problem +
                       "): resuming from the other memory slot, " + std::to_string(n) +
                       " repetition" + (n == 1 ? "" : "s") + " learned (if the damaged slot "
                       "held a newer one, that one is lost)";
      }
    }
  }
  mode_ = MakeAgentMode(options_.protocol, core_, options_.peer_timeout, options_.sample_time);
  // Given the session up front, the agent knows before any message whether its memory is of
  // this run: refused at once (the processes already listening end at once too), and again to
  // the coordinator's first message (kRefusing), for one started after this agent.
  if (options_.session != 0) RefuseAnotherRunsMemory(core_.next(), now);
}

RunShape AgentEndpoint::Shape() const {
  return RunShape{core_.steps(), options_.sample_time, options_.protocol.mode};
}

void AgentEndpoint::OnRepetition(const repetition_t& message, TimePoint now) {
  if (stage_ == Stage::kRefusing) {
    OnRepetitionWhileRefusing(message, now);
    return;
  }
  if (finished()) return;
  const bool opens = message.phase == repetition_t::START || message.phase == repetition_t::END;
  if (opens && !coordinator_.bound() && !coordinator_.pinned() && !FitsRun(message, Shape())) {
    // Before the session is known a run of another p, T or mode may be anybody's (a stranger
    // on the network): it opens nothing and stops nothing; its line is kept for the failure
    // message should our own coordinator never be heard (docs/protocol.md, "Opening a session").
    unfit_start_ = RunMismatch(message, Shape(), "this agent's configuration");
    ++core_.ignored().out_of_range;
    return;
  }
  const bool was_bound = coordinator_.bound();
  if (!AdmitRepetition(coordinator_, message, opens, now, core_.ignored())) return;
  TransitionOn(Event::kCoordinatorHeard, now);
  if (!was_bound && RefuseAnotherRunsMemory(message.rep, now)) return;  // just adopted
  switch (message.phase) {
    case repetition_t::START:
      OnStart(message, now);
      break;
    case repetition_t::END:
      OnEnd(message.rep, now);
      break;
    case repetition_t::STOP:
      TransitionOn(Event::kStop, now);
      break;
    case repetition_t::ABORT:
      Fail(DescribeAbort(message.rep), now);
      break;
    default:
      ++core_.ignored().out_of_range;
  }
}

void AgentEndpoint::OnRepetitionWhileRefusing(const repetition_t& message, TimePoint now) {
  // Any message of the run's (pinned) session: its coordinator listens now, perhaps started
  // after the refusal went out; it hears it this time and ABORTs the run for the plant.
  if (!AdmitRepetition(coordinator_, message, /*may_open=*/true, now, core_.ignored())) return;
  core_.SendRefusal(RunSession(), refusal_.rep, refusal_.memory_session);
  TransitionOn(Event::kCoordinatorHeard, now);
}

void AgentEndpoint::OnStart(const repetition_t& message, TimePoint now) {
  if (const RunShape ours = Shape(); !FitsRun(message, ours)) {
    Refuse(RunMismatch(message, ours, "this agent's configuration"), message.rep, now);
    return;
  }
  const int next = core_.next();
  if (!core_.diverged().empty() && message.rep == next) {
    // The coordinator took our last report, but the input it would play is not a number.
    Fail("stopped at " + core_.diverged(), now);
    return;
  }
  // Another repetition is counted, yet heard: it may be the replay of n - 1, or a memory that
  // does not fit the run.
  const bool of_next = AdmitRep(message.rep, next, core_.ignored());
  TransitionOn(of_next ? Event::kStartOfNext : Event::kStartOfOther, now);
  CheckMemoryFitsTheRun(message.rep, now);
  if (!finished()) mode_->OnStart(message.rep);
}

void AgentEndpoint::OnEnd(int rep, TimePoint now) {
  TransitionOn(Event::kEnd, now);
  const int next = core_.next();
  if (core_.HasSavedReport(rep)) {
    mode_->OnEndOfLearned(rep);
  } else if (AdmitRep(rep, next, core_.ignored())) {
    mode_->OnEndOfRunning();
  }
}

void AgentEndpoint::OnOutput(const axis_output_t& message, TimePoint now) {
  if (!TakesPart()) return;
  if (!AdmitSession(coordinator_, message.session, core_.ignored())) return;
  const int next = core_.next();
  if (message.rep < next && !mode_->AnswersOutputsOf(message.rep)) {
    ++core_.ignored().stale;
    return;
  }
  if (message.rep > next || message.step < 0 || message.step > core_.steps()) {
    ++core_.ignored().out_of_range;
    return;
  }
  // Before the plant counts as heard: one NaN learned from would stay in the memory for good.
  // The velocity is NaN when the plant has none, which matters only when it is learned.
  if (!std::isfinite(message.position) ||
      (core_.output() == OutputKind::kVelocity && !std::isfinite(message.velocity))) {
    ++core_.ignored().rejected;
    return;
  }
  plant_heard_ = now;
  mode_->OnOutput(message);
}

void AgentEndpoint::OnHistory(const axis_history_t& message, TimePoint now) {
  if (!TakesPart()) return;
  if (!AdmitSession(coordinator_, message.session, core_.ignored())) return;
  if (message.rep < core_.next() && !core_.HasSavedReport(message.rep)) {
    ++core_.ignored().stale;
    return;
  }
  switch (mode_->OnHistory(message)) {
    case AgentMode::Heard::kIgnored:
      break;
    case AgentMode::Heard::kPlant:
      plant_heard_ = now;
      break;
    case AgentMode::Heard::kLearned:
      plant_heard_ = now;
      TransitionOn(Event::kLearned, now);
      break;
  }
}

void AgentEndpoint::OnTimer(TimePoint now) {
  if (finished()) return;
  const std::string silence = coordinator_.Silence(now);
  if (stage_ == Stage::kRefusing) {
    // No coordinator came: the refusal (failure()) is why this agent ends, not its silence.
    if (!silence.empty()) TransitionOn(Event::kFailure, now);
    return;
  }
  if (!silence.empty()) {
    Fail(unfit_start_.empty() || coordinator_.bound() ? silence
                                                      : silence + " (heard only: " + unfit_start_ + ")",
         now);
  } else if (stage_ == Stage::kRunning && now - plant_heard_ >= mode_->plant_timeout()) {
    Fail("no message on " + mode_->PlantChannels() + " for rep " +
             std::to_string(core_.next()) + " within " + FormatSeconds(mode_->plant_timeout()) +
             ": is plant_server running?",
         now);
  }
}

AgentEndpoint::TimePoint AgentEndpoint::next_deadline() const {
  TimePoint deadline = coordinator_.deadline();
  if (stage_ == Stage::kRunning) {
    deadline = std::min(deadline, plant_heard_ + mode_->plant_timeout());
  }
  return deadline;
}

void AgentEndpoint::CheckMemoryFitsTheRun(int coordinator_rep, TimePoint now) {
  // While the coordinator runs rep j, every agent has learned j - 1 or j (the coordinator moves
  // on only with every report), so j is next or next - 1; or j + 1, when a power cut took j
  // from the coordinator's journal after START(j + 1) was out: j is next - 2, answered from the
  // report kept of it. Anything else, said again for longer than a delayed copy could explain,
  // is a memory of another run (or one lost on a restart).
  const int next = core_.next();
  const bool fits = coordinator_rep < 1 || coordinator_rep == next || coordinator_rep == next - 1 ||
                    (coordinator_rep == next - 2 && core_.HasSavedReport(coordinator_rep));
  if (fits) {
    unfit_since_.reset();
    return;
  }
  if (!unfit_since_) unfit_since_ = now;
  if (now - *unfit_since_ < kUnfitMemoryGrace) return;
  const int learned = core_.learner().memory().completed_repetitions;
  const AgentStore* store = core_.store();
  const std::string where = store != nullptr ? store->dir() : std::string("(no --memory)");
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
         coordinator_rep, now);
}

bool AgentEndpoint::RefuseAnotherRunsMemory(int rep, TimePoint now) {
  const std::optional<int64_t>& memory = core_.restored_session();
  const int64_t run = RunSession();
  if (!memory || *memory == run) return false;
  const int learned = core_.learner().memory().completed_repetitions;
  const std::string dir = core_.store()->dir();  // something was restored: there is a store
  Refuse("the run is session " + std::to_string(run) + " but this agent's memory " + dir +
             " was written in session " + std::to_string(*memory) + " (" +
             std::to_string(learned) + " repetition" + (learned == 1 ? "" : "s") +
             " learned): it is another run's memory; give a fresh --memory folder (or delete " +
             dir + "), or continue that run (dlc launch --resume, or every process with "
             "--session " + std::to_string(*memory) + ")",
         rep, now, *memory);
  return true;
}

int64_t AgentEndpoint::RunSession() const {
  return coordinator_.bound() ? coordinator_.session() : options_.session;
}

void AgentEndpoint::Fail(const std::string& why, TimePoint now) {
  FailOn(why, Event::kFailure, now);
}

void AgentEndpoint::Refuse(const std::string& why, int rep, TimePoint now,
                           int64_t memory_session) {
  core_.SendRefusal(RunSession(), rep, memory_session);
  refusal_ = Refusal{rep, memory_session};
  FailOn(why, Event::kRefusal, now);
}

void AgentEndpoint::FailOn(const std::string& why, Event event, TimePoint now) {
  failure_ = "axis_agent " + std::to_string(core_.axis()) + ": " + why;
  TransitionOn(event, now);
}

std::string AgentEndpoint::RefusingNote() const {
  if (stage_ != Stage::kRefusing) return "";
  return failure_ + " (refusing: it tells the coordinator of session " +
         std::to_string(RunSession()) + " again as soon as it hears it, within --peer-timeout " +
         FormatSeconds(options_.peer_timeout) + ", then exits)";
}

std::string AgentEndpoint::Summary() const {
  return "axis_agent " + std::to_string(core_.axis()) + ": session " +
         std::to_string(coordinator_.session()) + ", repetitions learned " +
         std::to_string(core_.learner().memory().completed_repetitions) + ", " +
         core_.ignored().ToString() + ", restart requests " +
         std::to_string(core_.restart_requests()) +
         (IdentificationSummary().empty() ? "" : "; " + IdentificationSummary());
}

std::string AgentEndpoint::IdentificationSummary() const {
  const AxisLearner& learner = core_.learner();
  const std::optional<InputInfluenceIdentification>& identification =
      learner.memory().identification;
  if (!identification) return "";
  if (identification->identified()) return learner.IdentificationLine();
  const int done = identification->repetitions();
  return "identifying C_iB_i from its own input and output, " + std::to_string(done) +
         " repetition" + (done == 1 ? "" : "s") + " done";
}

}  // namespace dlc
