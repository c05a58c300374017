#include "plant_server/plant_endpoint.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "dlc/common/text_format.h"
#include "dlc/protocol/admission.h"
#include "dlc/protocol/channels.h"
#include "dlc/protocol/refusal.h"

namespace dlc {

PlantEndpoint::PlantEndpoint(std::unique_ptr<Plant> plant, Outbox& outbox, Options options,
                             TimePoint now)
    : plant_(std::move(plant)),
      outbox_(outbox),
      options_(std::move(options)),
      num_axes_(plant_->num_axes()),
      tape_(num_axes_, plant_->steps()),
      outputs_(num_axes_),
      history_nonces_(num_axes_, 0),
      overtaken_acks_(num_axes_, 0),
      tables_ahead_(num_axes_),
      nonces_(std::random_device{}()),
      answered_(num_axes_, false),
      coordinator_(RepetitionChannel(), options_.peer_timeout, now),
      axis_heard_(num_axes_, now),
      restarts_by_axis_(num_axes_, 0) {
  if (options_.session != 0) coordinator_.Pin(options_.session);
  if (!(options_.time_scale >= 0.0) ||
      (options_.mode == ProtocolMode::kRealtime && options_.time_scale == 0.0)) {
    throw std::invalid_argument("plant endpoint: time_scale must be >= 0, and > 0 in realtime");
  }
  if (options_.mode != ProtocolMode::kLockstep && options_.time_scale > 0.0) {
    clock_.emplace(std::chrono::duration_cast<Duration>(
        std::chrono::duration<double>(plant_->sample_time() * options_.time_scale)));
  }
}

// ---- The state machine: its stages, its one table of transitions, and what each entry does.

int8_t PlantEndpoint::StatusOf(Stage stage) {
  switch (stage) {
    case Stage::kIdle:
      return plant_status_t::IDLE;
    case Stage::kDone:
      return plant_status_t::DONE;
    default:
      return plant_status_t::RUNNING;
  }
}

bool PlantEndpoint::MayFollow(Stage from, Stage to) {
  // A repetition starts from kIdle, from kDone (the next one) or, in lock-step, from kStepping
  // again (an agent's restart request); it then follows its mode's line to kDone.
  switch (to) {
    case Stage::kStepping:
      return from == Stage::kIdle || from == Stage::kDone || from == Stage::kStepping;
    case Stage::kArming:
      return from == Stage::kIdle || from == Stage::kDone;
    case Stage::kCollecting:
      // Batch: also from kDelivering, on the next START before every acknowledgement is in (the
      // coordinator starts it only once every agent has reported, so has learned).
      return from == Stage::kIdle || from == Stage::kDone || from == Stage::kDelivering;
    case Stage::kPlayingLive:
      return from == Stage::kArming;
    case Stage::kPlayingTables:
      return from == Stage::kCollecting;
    case Stage::kDelivering:
      return from == Stage::kPlayingLive || from == Stage::kPlayingTables;
    case Stage::kDone:
      return from == Stage::kStepping || from == Stage::kDelivering;
    case Stage::kIdle:
      return false;
  }
  return false;
}

PlantEndpoint::Stage PlantEndpoint::FirstStage() const {
  switch (options_.mode) {
    case ProtocolMode::kLockstep:
      return Stage::kStepping;
    case ProtocolMode::kRealtime:
      return Stage::kArming;
    case ProtocolMode::kBatch:
      return Stage::kCollecting;
  }
  return Stage::kStepping;
}

void PlantEndpoint::TransitionTo(Stage next, TimePoint now) {
  if (!MayFollow(stage_, next)) {
    throw std::logic_error("plant endpoint: no transition from stage " +
                           std::to_string(static_cast<int>(stage_)) + " to " +
                           std::to_string(static_cast<int>(next)));
  }
  stage_ = next;
  switch (next) {
    case Stage::kStepping:
    case Stage::kArming:
    case Stage::kCollecting:
      // Repetition rep_ from step 0: the plant at its start, an empty tape, y(0) measured.
      plant_->Reset(rep_);  // its noise is that of rep_, however often it runs
      std::fill(axis_heard_.begin(), axis_heard_.end(), now);
      tape_.Clear();
      tape_.Measured(0, plant_->Measure(), plant_->has_velocity());
      // Lock-step and realtime ask every axis for u(0); batch waits for the tables, unless
      // they came ahead of the START.
      if (next != Stage::kCollecting) PublishStep(now);
      SendStatus();
      if (next == Stage::kCollecting) TakeTablesAhead(now);
      break;
    case Stage::kPlayingLive:
      clock_->Start(now);  // step 0 now, step k at now + k P
      PlayDueSteps(now);
      break;
    case Stage::kPlayingTables:
      if (clock_) {
        clock_->Start(now);
        PlayDueSteps(now);
      } else {
        while (!finished() && plant_->step() < plant_->steps()) PlayStep();  // at once
        if (!finished()) TransitionTo(Stage::kDelivering, now);
      }
      break;
    case Stage::kDelivering:
      std::fill(answered_.begin(), answered_.end(), false);
      std::fill(axis_heard_.begin(), axis_heard_.end(), now);
      // Batch: what was applied is final now, and the coordinator may check the reports the
      // agents send as they learn. Said before the histories, so that DONE leads them.
      if (SaysDoneWhileDelivering()) SendStatus();
      for (int i = 0; i < num_axes_; ++i) {
        history_nonces_[i] = NewNonce();
        SendHistory(i);
      }
      retransmit_at_ = now + options_.retransmit_interval;
      break;
    case Stage::kDone:
      if (!SaysDoneWhileDelivering()) SendStatus();  // batch said DONE when it delivered
      break;
    case Stage::kIdle:
      break;
  }
}

// ---- Messages.

void PlantEndpoint::OnRepetition(const repetition_t& message, TimePoint now) {
  if (finished()) return;
  // Without --session only a START can open a session (an END or STOP of a run we never saw is
  // not ours; given --session, any message of it is: CoordinatorWatch::Admit), and only one
  // this plant can run: before the session is known, a START of another p or T may be
  // anybody's (it is remembered for the failure message); in our session it is a wrong setup.
  const bool opens = message.phase == repetition_t::START;
  const bool fits = FitsRun(message, Shape());
  if (opens && !coordinator_.bound() && !coordinator_.pinned() && (!fits || message.rep < 1)) {
    if (!fits) {
      unfit_start_ = RunMismatch(message, Shape(), "this plant");
      // Repeated for longer than a stray or delayed copy could explain, and nothing else heard:
      // the coordinator of this plant's run has another split's file. Refuse it now.
      if (!unfit_since_) unfit_since_ = now;
      if (now - *unfit_since_ >= kUnfitStartGrace) {
        Refuse(unfit_start_, message.session, message.rep);
        return;
      }
    }
    ++ignored_.out_of_range;
    return;
  }
  if (!AdmitRepetition(coordinator_, message, opens, now, ignored_)) return;
  switch (message.phase) {
    case repetition_t::START:
      if (!fits) {
        Refuse(RunMismatch(message, Shape(), "this plant"), message.session, message.rep);
      } else {
        OnStart(message, now);
      }
      break;
    case repetition_t::END:
      break;  // for the agents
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

void PlantEndpoint::OnStart(const repetition_t& message, TimePoint now) {
  if (message.rep < 1) {
    ++ignored_.out_of_range;  // repetitions count from 1 (the plant's noise is that of rep_)
    return;
  }
  if (stage_ == Stage::kIdle || (state() == plant_status_t::DONE && message.rep == rep_ + 1)) {
    for (int i = 0; i < num_axes_; ++i) {
      // Batch: the START may overtake an acknowledgement on its way (the agent sends its report
      // first, and the coordinator starts on the reports).
      const bool overtaken = stage_ == Stage::kDelivering && !answered_[i];
      overtaken_acks_[i] = overtaken ? history_nonces_[i] : 0;
    }
    rep_ = message.rep;
    restarts_this_rep_ = 0;
    std::fill(restarts_by_axis_.begin(), restarts_by_axis_.end(), 0);
    TransitionTo(FirstStage(), now);
  } else if (message.rep == rep_) {
    ++ignored_.duplicate;  // the coordinator's heartbeat: tell it where we are
    SendStatus();
  } else if (message.rep < rep_) {
    ++ignored_.stale;
  } else {
    ++ignored_.out_of_range;  // a START(j+1) while j still runs, or a skipped repetition
  }
}

bool PlantEndpoint::IsForUs(int axis, int64_t session) {
  if (finished()) return false;
  if (axis < 0 || axis >= num_axes_) {
    ++ignored_.out_of_range;
    return false;
  }
  return AdmitSession(coordinator_, session, ignored_);
}

void PlantEndpoint::OnInput(int axis, const axis_input_t& message, TimePoint now) {
  if (!IsForUs(axis, message.session)) return;
  if (message.restart == axis_input_t::REFUSE) {
    Fail("axis_agent " + std::to_string(axis) + " refused the run on " + AxisInputChannel(axis) +
         " and quit: its --memory folder is another run's or lost, or its file is of another "
         "split (its own error says which); fix that agent and start the run again");
    return;
  }
  if (message.rep == rep_ - 1 && message.step == plant_->steps() && message.restart == 0 &&
      overtaken_acks_[axis] != 0 && message.answers == overtaken_acks_[axis] &&
      std::isfinite(message.u)) {
    overtaken_acks_[axis] = 0;  // expected (§6.5): not counted; a copy of it is stale
    axis_heard_[axis] = now;
    return;
  }
  if (!Running()) {
    // After DONE(j) every input of j is a late duplicate of an ack already counted.
    CountAfterEnd(message.rep, rep_, ignored_);
    return;
  }
  if (!AdmitRep(message.rep, rep_, ignored_)) return;
  switch (stage_) {
    case Stage::kStepping:
      OnAnswer(axis, message, now);
      return;
    case Stage::kArming:
    case Stage::kPlayingLive:
      OnLiveInput(axis, message, now);
      return;
    case Stage::kDelivering:
      OnHistoryAck(axis, message, now);
      return;
    default:
      // Batch takes no per-sample input: the tables are its inputs.
      ++(message.step < plant_->step() ? ignored_.stale : ignored_.out_of_range);
      return;
  }
}

void PlantEndpoint::OnAnswer(int axis, const axis_input_t& message, TimePoint now) {
  const int k = plant_->step();
  if (message.step < k) {
    ++ignored_.stale;
    return;
  }
  if (message.step > k) {
    ++ignored_.out_of_range;
    return;
  }
  // An input for step k exists only once output k does: one sent before it (a guess at the
  // next step) or by someone who never saw it carries another nonce. Restart requests too.
  if (!AcceptAnswer(axis, message, /*history_ack=*/false, now)) return;
  if (message.restart) {
    OnRestartRequest(axis, now);
    return;
  }
  if (!FirstAnswer(axis)) return;
  if (k < plant_->steps()) tape_.Write(axis, k, message.u);
  if (!AllAnswered()) return;
  if (k < plant_->steps()) {
    PlayStep();
    if (!finished()) PublishStep(now);
  } else {
    TransitionTo(Stage::kDone, now);  // the answers to output p are acks: all of rep_ is out
  }
}

void PlantEndpoint::OnLiveInput(int axis, const axis_input_t& message, TimePoint now) {
  // The input for the step the clock takes next; no restarts: a played repetition never runs
  // again (a restarted agent gets the whole history instead).
  if (message.restart || message.step != plant_->step() || message.step >= plant_->steps()) {
    ++(message.step < plant_->step() ? ignored_.stale : ignored_.out_of_range);
    return;
  }
  if (!AcceptAnswer(axis, message, /*history_ack=*/false, now) || !FirstAnswer(axis)) return;
  tape_.Write(axis, message.step, message.u);  // applied at the step's deadline
  if (stage_ == Stage::kArming && AllAnswered()) TransitionTo(Stage::kPlayingLive, now);
}

void PlantEndpoint::OnHistoryAck(int axis, const axis_input_t& message, TimePoint now) {
  if (message.restart || message.step != plant_->steps()) {
    ++(message.step < plant_->step() ? ignored_.stale : ignored_.out_of_range);
    return;
  }
  if (!AcceptAnswer(axis, message, /*history_ack=*/true, now) || !FirstAnswer(axis)) return;
  if (AllAnswered()) TransitionTo(Stage::kDone, now);
}

void PlantEndpoint::OnRestartRequest(int axis, TimePoint now) {
  // The agent lost its record of rep j; its input for j is unchanged (it learns only from a
  // complete repetition), so running j again from the start reproduces the same samples.
  ++restarts_;
  ++restarts_this_rep_;
  ++restarts_by_axis_[axis];
  most_restarts_in_a_rep_ = std::max(most_restarts_in_a_rep_, restarts_this_rep_);
  if (restarts_this_rep_ > options_.max_restarts_per_repetition) {
    // Name the axis that asked most: the one that kept asking, not whoever came last.
    const int worst = static_cast<int>(
        std::max_element(restarts_by_axis_.begin(), restarts_by_axis_.end()) -
        restarts_by_axis_.begin());
    Fail("rep " + std::to_string(rep_) + " was restarted " + std::to_string(restarts_this_rep_) +
         " times (more than " + std::to_string(options_.max_restarts_per_repetition) + "), " +
         std::to_string(restarts_by_axis_[worst]) + " of them asked on " +
         AxisInputChannel(worst) + ": is axis_agent --axis " + std::to_string(worst) +
         " crashing in a loop, or is someone else publishing restart = 1 on " +
         AxisInputChannel(worst) + "?");
    return;
  }
  TransitionTo(Stage::kStepping, now);
}

bool PlantEndpoint::AcceptAnswer(int axis, const axis_input_t& message, bool history_ack,
                                 TimePoint now) {
  if (!AnswersOurs(axis, message, history_ack)) return false;
  // Checked before the axis counts as heard: an agent answering NaN is not alive. Acks and
  // restart requests carry an unused u, which the agent sends as 0: non-finite there is as
  // wrong as anywhere.
  if (!std::isfinite(message.u)) {
    ++ignored_.rejected;
    return false;
  }
  axis_heard_[axis] = now;
  return true;
}

bool PlantEndpoint::FirstAnswer(int axis) {
  if (answered_[axis]) {
    ++ignored_.duplicate;
    return false;
  }
  answered_[axis] = true;
  return true;
}

bool PlantEndpoint::AllAnswered() const {
  return std::all_of(answered_.begin(), answered_.end(), [](bool a) { return a; });
}

void PlantEndpoint::OnTable(int axis, const axis_table_t& message, TimePoint now) {
  if (!IsForUs(axis, message.session)) return;
  const bool ahead = message.rep == rep_ + 1 && state() == plant_status_t::DONE;
  if (options_.mode != ProtocolMode::kBatch || (message.rep > rep_ && !ahead) ||
      (message.rep == rep_ && stage_ == Stage::kIdle)) {
    ++ignored_.out_of_range;
    return;
  }
  if (!ahead && (message.rep < rep_ || stage_ == Stage::kDone)) {
    ++ignored_.stale;  // a repeated table of a repetition every agent has the history of
    return;
  }
  const std::optional<Eigen::Map<const Eigen::VectorXd>> table = CheckedTable(message);
  if (!table) return;
  axis_heard_[axis] = now;
  if (ahead) {
    KeepTableAhead(axis, *table);
    return;
  }
  if (tape_.HasRow(axis)) {
    // The agent sends its table at every repeated START until it has the history; the first
    // table stays, so that no message can change a repetition once it is in.
    ++(*table == tape_.Row(axis) ? ignored_.duplicate : ignored_.conflicting);
    if (stage_ == Stage::kDelivering && !answered_[axis]) {
      SendHistory(axis);  // it asks again: it lacks the history (lost, or it was restarted)
      ++retransmissions_;
    }
    return;
  }
  tape_.WriteRow(axis, *table);
  if (tape_.IsFull()) TransitionTo(Stage::kPlayingTables, now);
}

std::optional<Eigen::Map<const Eigen::VectorXd>> PlantEndpoint::CheckedTable(
    const axis_table_t& message) {
  const auto p = static_cast<std::size_t>(plant_->steps());
  if (message.num_inputs != plant_->steps() || message.input.size() != p) {
    ++ignored_.out_of_range;
    return std::nullopt;
  }
  const Eigen::Map<const Eigen::VectorXd> table(message.input.data(), plant_->steps());
  if (!table.allFinite()) {
    ++ignored_.rejected;  // before the axis counts as heard, as for a lock-step input
    return std::nullopt;
  }
  return table;
}

void PlantEndpoint::KeepTableAhead(int axis, const Eigen::VectorXd& table) {
  Eigen::VectorXd& kept = tables_ahead_[axis];
  if (kept.size() == 0) {
    kept = table;
  } else {
    // As in the tape: the first table stays.
    ++(table == kept ? ignored_.duplicate : ignored_.conflicting);
  }
}

void PlantEndpoint::TakeTablesAhead(TimePoint now) {
  for (int i = 0; i < num_axes_; ++i) {
    if (tables_ahead_[i].size() == 0) continue;
    tape_.WriteRow(i, tables_ahead_[i]);
    tables_ahead_[i].resize(0);
  }
  if (tape_.IsFull()) TransitionTo(Stage::kPlayingTables, now);
}

void PlantEndpoint::OnTimer(TimePoint now) {
  if (finished()) return;
  const std::string silence = coordinator_.Silence(now);
  if (!silence.empty()) {
    Fail(unfit_start_.empty() ? silence : silence + " (heard only: " + unfit_start_ + ")");
    return;
  }
  if (!Running()) return;
  if (Playing()) PlayDueSteps(now);
  for (int i = 0; i < num_axes_; ++i) {
    if (WaitingFor(i) && now - axis_heard_[i] >= options_.peer_timeout) {
      Fail(WaitDescription(i) + " for " + FormatSeconds(options_.peer_timeout) +
           ": is axis_agent --axis " + std::to_string(i) + " running?");
      return;
    }
  }
  if (Retransmits() && now >= retransmit_at_) {
    for (int i = 0; i < num_axes_; ++i) {
      if (!answered_[i]) {
        if (stage_ != Stage::kDelivering) {
          outbox_.SendOutput(i, outputs_[i]);
        } else {
          SendHistory(i);
        }
        ++retransmissions_;
      }
    }
    retransmit_at_ = now + options_.retransmit_interval;
  }
}

PlantEndpoint::TimePoint PlantEndpoint::next_deadline() const {
  TimePoint deadline = coordinator_.deadline();
  if (coordinator_.bound() && Running()) {
    if (Retransmits()) deadline = std::min(deadline, retransmit_at_);
    if (Playing() && clock_) deadline = std::min(deadline, clock_->deadline());
    for (int i = 0; i < num_axes_; ++i) {
      if (WaitingFor(i)) deadline = std::min(deadline, axis_heard_[i] + options_.peer_timeout);
    }
  }
  return deadline;
}

bool PlantEndpoint::Retransmits() const {
  // What is waited for is sent again: an output (stepping, arming) or a history (delivering).
  return stage_ == Stage::kStepping || stage_ == Stage::kArming || stage_ == Stage::kDelivering;
}

bool PlantEndpoint::WaitingFor(int axis) const {
  switch (stage_) {
    case Stage::kStepping:
    case Stage::kArming:
    case Stage::kDelivering:
      return !answered_[axis];
    case Stage::kCollecting:
      return !tape_.HasRow(axis);
    default:
      return false;  // playing: the clock goes on without anyone; idle, done: nothing is due
  }
}

std::string PlantEndpoint::WaitDescription(int axis) const {
  const std::string rep = "rep " + std::to_string(rep_);
  switch (stage_) {
    case Stage::kCollecting:
      return "no input table on " + AxisTableChannel(axis) + " for " + rep;
    case Stage::kDelivering:
      return "no acknowledgement on " + AxisInputChannel(axis) + " of " +
             AxisHistoryChannel(axis) + " for " + rep;
    default:
      return "no reply on " + AxisInputChannel(axis) + " to " + rep + " step " +
             std::to_string(plant_->step());
  }
}

// ---- Playing.

void PlantEndpoint::PlayStep() {
  Eigen::VectorXd u;
  // The tape records what the actuators apply (saturated), which the histories report.
  total_misses_ += tape_.Apply(plant_->step(), &u,
                               [this](Eigen::VectorXd& input) { input = plant_->Saturate(input); });
  try {
    plant_->Step(u);
  } catch (const PlantFailure& failure) {
    // As in dlc simulate, the run stops here; the coordinator keeps the repetitions done.
    Fail("repetition " + std::to_string(rep_) + ", sample " + std::to_string(plant_->step()) +
         ": " + failure.what());
    TellCoordinator(plant_status_t::FAILED, coordinator_.session(), rep_);
    return;
  }
  tape_.Measured(plant_->step(), plant_->Measure(), plant_->has_velocity());
  std::fill(answered_.begin(), answered_.end(), false);
}

void PlantEndpoint::PlayDueSteps(TimePoint now) {
  while (Playing() && clock_->IsDue(now)) {
    lateness_.Record(clock_->Take(now), clock_->period());
    PlayStep();
    if (finished()) return;
    if (plant_->step() == plant_->steps()) {
      TransitionTo(Stage::kDelivering, now);
    } else if (stage_ == Stage::kPlayingLive) {
      PublishStep(now);  // live: the next step's inputs are asked for now
    }
  }
}

void PlantEndpoint::SendHistory(int axis) {
  axis_history_t history = tape_.History(axis);
  history.session = coordinator_.session();
  history.rep = rep_;
  history.nonce = history_nonces_[axis];
  outbox_.SendHistory(axis, history);
}

std::int64_t PlantEndpoint::NewNonce() {
  std::int64_t nonce = 0;
  while (nonce == 0) nonce = static_cast<std::int64_t>(nonces_());
  return nonce;
}

bool PlantEndpoint::AnswersOurs(int axis, const axis_input_t& message, bool history_ack) {
  const std::int64_t expected = history_ack ? history_nonces_[axis] : outputs_[axis].nonce;
  if (message.answers == expected) return true;
  ++ignored_.unbound;
  return false;
}

void PlantEndpoint::PublishStep(TimePoint now) {
  const std::vector<JointMeasurement> measured = plant_->Measure();
  const bool velocity = plant_->has_velocity();
  for (int i = 0; i < num_axes_; ++i) {
    axis_output_t& out = outputs_[i];
    out.utime = 0;  // stamped by the transport when published
    out.session = coordinator_.session();
    out.rep = rep_;
    out.step = plant_->step();
    out.position = measured[i].position;
    out.velocity = velocity ? measured[i].velocity : std::numeric_limits<double>::quiet_NaN();
    out.nonce = NewNonce();  // retransmissions repeat it: they are the same output
    answered_[i] = false;
    outbox_.SendOutput(i, out);
  }
  retransmit_at_ = now + options_.retransmit_interval;
}

void PlantEndpoint::SendStatus() { outbox_.SendStatus(Status()); }

void PlantEndpoint::Refuse(const std::string& why, int64_t session, int rep) {
  Fail(why);
  TellCoordinator(plant_status_t::REFUSED, session, rep);
}

void PlantEndpoint::TellCoordinator(int8_t state, int64_t session, int rep) {
  plant_status_t status = Status();
  status.session = session;
  status.rep = rep;
  status.state = state;
  for (int copy = 0; copy < kRefusalCopies; ++copy) outbox_.SendStatus(status);
}

plant_status_t PlantEndpoint::Status() const {
  plant_status_t status{};
  status.utime = 0;
  status.session = coordinator_.session();
  status.rep = rep_;
  status.step = plant_->step();
  status.state = state();
  const bool done = status.state == plant_status_t::DONE;
  status.ignored_messages = ignored_.total();
  status.retransmissions = retransmissions_;
  status.restarts = restarts_;
  status.num_axes = num_axes_;
  status.misses.assign(tape_.misses().begin(), tape_.misses().end());
  status.applied_digest.assign(num_axes_, 0);
  if (done) {
    for (int i = 0; i < num_axes_; ++i) {
      status.applied_digest[i] = static_cast<std::int64_t>(tape_.digest(i));
    }
  }
  status.total_misses = total_misses_;
  status.steps_timed = lateness_.count();
  status.lateness_p50 = lateness_.Quantile(0.5);
  status.lateness_p99 = lateness_.Quantile(0.99);
  status.lateness_max = lateness_.max();
  status.overruns = lateness_.overruns();
  return status;
}

int8_t PlantEndpoint::state() const {
  return stage_ == Stage::kDelivering && SaysDoneWhileDelivering() ? plant_status_t::DONE
                                                                   : StatusOf(stage_);
}

void PlantEndpoint::Fail(const std::string& why) { failure_ = "plant_server: " + why; }

RunShape PlantEndpoint::Shape() const {
  return RunShape{plant_->steps(), plant_->sample_time(), options_.mode};
}

std::string PlantEndpoint::Summary() const {
  return "plant_server: session " + std::to_string(coordinator_.session()) + ", last rep " +
         std::to_string(rep_) + ", " + ignored_.ToString() + ", retransmissions " +
         std::to_string(retransmissions_) + ", repetitions restarted " + std::to_string(restarts_) + " (most in one repetition " +
         std::to_string(most_restarts_in_a_rep_) + ")" +
         (options_.mode == ProtocolMode::kLockstep
              ? std::string()
              : ", " + ToString(options_.mode) + ": misses " + std::to_string(total_misses_) +
                    (lateness_.count() > 0 ? ", " + lateness_.Summary() : std::string()));
}

}  // namespace dlc
