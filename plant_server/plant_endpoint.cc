#include "plant_server/plant_endpoint.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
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
      outputs_(num_axes_),
      history_nonces_(num_axes_, 0),
      nonces_(std::random_device{}()),
      inputs_(Eigen::VectorXd::Zero(num_axes_)),
      answered_(num_axes_, false),
      coordinator_(RepetitionChannel(), options_.peer_timeout, now),
      axis_heard_(num_axes_, now),
      positions_(num_axes_),
      velocities_(num_axes_),
      applied_(num_axes_),
      held_(num_axes_),
      tables_(num_axes_),
      has_table_(num_axes_, false),
      misses_this_rep_(num_axes_, 0),
      applied_digests_(num_axes_),
      restarts_by_axis_(num_axes_, 0) {
  if (options_.session != 0) coordinator_.Pin(options_.session);
  if (!(options_.time_scale >= 0.0) ||
      (options_.mode == ProtocolMode::kRealtime && options_.time_scale == 0.0)) {
    throw std::invalid_argument("plant endpoint: time_scale must be >= 0, and > 0 in realtime");
  }
}

void PlantEndpoint::OnRepetition(const repetition_t& message, TimePoint now) {
  if (finished()) return;
  // Only a START can open a session (an END or STOP of a run we never saw is not ours), and
  // only one this plant can run: before the session is known, a START of another p or T may be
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
      } else if (state_ == plant_status_t::IDLE ||
                 (state_ == plant_status_t::DONE && message.rep == rep_ + 1)) {
        restarts_this_rep_ = 0;
        std::fill(restarts_by_axis_.begin(), restarts_by_axis_.end(), 0);
        StartRepetition(message.rep, now);
      } else if (message.rep == rep_) {
        ++ignored_.duplicate;  // the coordinator's heartbeat: tell it where we are
        SendStatus();
      } else if (message.rep < rep_) {
        ++ignored_.stale;
      } else {
        ++ignored_.out_of_range;  // a START(j+1) while j still runs, or a skipped repetition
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
  if (state_ != plant_status_t::RUNNING || message.rep < rep_) {
    // After DONE(j) every input of j is a late duplicate of an ack already counted.
    if (message.rep <= rep_) {
      ++ignored_.stale;
    } else {
      ++ignored_.out_of_range;
    }
    return;
  }
  if (message.rep > rep_) {
    ++ignored_.out_of_range;
    return;
  }
  if (stage_ != Stage::kLockstep) {
    // Realtime inputs while playing; acknowledgements of the histories. No restarts: a played
    // repetition never runs again (a restarted agent gets the whole history instead).
    const bool ack = stage_ == Stage::kDelivering && message.step == plant_->steps();
    const bool input = (stage_ == Stage::kPlaying || stage_ == Stage::kArming) &&
                       options_.mode == ProtocolMode::kRealtime &&
                       message.step == plant_->step() && message.step < plant_->steps();
    if (message.restart || (!ack && !input)) {
      ++(message.step < plant_->step() ? ignored_.stale : ignored_.out_of_range);
      return;
    }
    if (!AnswersOurs(axis, message, /*history_ack=*/ack)) return;
    if (!std::isfinite(message.u)) {
      ++ignored_.rejected;
      return;
    }
    axis_heard_[axis] = now;
    if (answered_[axis]) {
      ++ignored_.duplicate;
      return;
    }
    answered_[axis] = true;
    const bool all = std::all_of(answered_.begin(), answered_.end(), [](bool a) { return a; });
    if (input) {
      inputs_(axis) = message.u;  // applied at the step's deadline
      if (stage_ == Stage::kArming && all) BeginPlaying(now);
    } else if (all) {
      state_ = plant_status_t::DONE;
      SendStatus();
    }
    return;
  }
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
  if (!AnswersOurs(axis, message, /*history_ack=*/false)) return;
  // Checked before the axis counts as heard: an agent answering NaN is not alive. Acks and
  // restart requests carry an unused u, which the agent sends as 0: non-finite there is as
  // wrong as anywhere.
  if (!std::isfinite(message.u)) {
    ++ignored_.rejected;
    return;
  }
  axis_heard_[axis] = now;
  if (message.restart) {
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
    StartRepetition(rep_, now);
    return;
  }
  if (answered_[axis]) {
    ++ignored_.duplicate;
    return;
  }
  answered_[axis] = true;
  if (k < plant_->steps()) inputs_(axis) = message.u;
  if (!std::all_of(answered_.begin(), answered_.end(), [](bool a) { return a; })) return;

  if (k < plant_->steps()) {
    StepPlant();
    PublishStep(now);
  } else {
    state_ = plant_status_t::DONE;
    SendStatus();
  }
}

void PlantEndpoint::OnTable(int axis, const axis_table_t& message, TimePoint now) {
  if (!IsForUs(axis, message.session)) return;
  if (options_.mode != ProtocolMode::kBatch || message.rep > rep_ ||
      (message.rep == rep_ && state_ == plant_status_t::IDLE)) {
    ++ignored_.out_of_range;
    return;
  }
  if (message.rep < rep_ || state_ == plant_status_t::DONE) {
    ++ignored_.stale;  // a repeated table of a repetition every agent has the history of
    return;
  }
  const auto p = static_cast<std::size_t>(plant_->steps());
  if (message.num_inputs != plant_->steps() || message.input.size() != p) {
    ++ignored_.out_of_range;
    return;
  }
  const Eigen::Map<const Eigen::VectorXd> table(message.input.data(), plant_->steps());
  if (!table.allFinite()) {
    ++ignored_.rejected;  // before the axis counts as heard, as for a lock-step input
    return;
  }
  axis_heard_[axis] = now;
  if (has_table_[axis]) {
    // The agent sends its table at every repeated START until it has the history; the first
    // table stays, so that no message can change a repetition once it is in.
    ++(table == tables_[axis] ? ignored_.duplicate : ignored_.conflicting);
    if (stage_ == Stage::kDelivering && !answered_[axis]) {
      SendHistory(axis);  // it asks again: it lacks the history (lost, or it was restarted)
      ++retransmissions_;
    }
    return;
  }
  tables_[axis] = table;
  has_table_[axis] = true;
  if (std::all_of(has_table_.begin(), has_table_.end(), [](bool h) { return h; })) {
    BeginPlaying(now);
  }
}

void PlantEndpoint::OnTimer(TimePoint now) {
  if (finished()) return;
  const std::string silence = coordinator_.Silence(now);
  if (!silence.empty()) {
    Fail(unfit_start_.empty() ? silence : silence + " (heard only: " + unfit_start_ + ")");
    return;
  }
  if (state_ != plant_status_t::RUNNING) return;
  if (stage_ == Stage::kPlaying) PlayDueSteps(now);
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
  if (coordinator_.bound() && state_ == plant_status_t::RUNNING) {
    if (Retransmits()) deadline = std::min(deadline, retransmit_at_);
    if (stage_ == Stage::kPlaying) deadline = std::min(deadline, step_deadline_);
    for (int i = 0; i < num_axes_; ++i) {
      if (WaitingFor(i)) deadline = std::min(deadline, axis_heard_[i] + options_.peer_timeout);
    }
  }
  return deadline;
}

bool PlantEndpoint::Retransmits() const {
  // What is waited for is sent again: an output (lockstep, arming) or a history (delivering).
  return stage_ == Stage::kLockstep || stage_ == Stage::kArming || stage_ == Stage::kDelivering;
}

bool PlantEndpoint::WaitingFor(int axis) const {
  switch (stage_) {
    case Stage::kLockstep:
    case Stage::kArming:
    case Stage::kDelivering:
      return !answered_[axis];
    case Stage::kCollecting:
      return !has_table_[axis];
    case Stage::kPlaying:
      return false;  // the clock goes on without anyone
  }
  return false;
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

PlantEndpoint::Duration PlantEndpoint::period() const {
  return std::chrono::duration_cast<Duration>(
      std::chrono::duration<double>(plant_->sample_time() * options_.time_scale));
}

void PlantEndpoint::StartRepetition(int rep, TimePoint now) {
  rep_ = rep;
  state_ = plant_status_t::RUNNING;
  plant_->Reset();
  std::fill(axis_heard_.begin(), axis_heard_.end(), now);
  std::fill(misses_this_rep_.begin(), misses_this_rep_.end(), 0);
  for (InputDigest& digest : applied_digests_) digest.Reset();
  switch (options_.mode) {
    case ProtocolMode::kLockstep:
      stage_ = Stage::kLockstep;
      PublishStep(now);
      break;
    case ProtocolMode::kRealtime:
      stage_ = Stage::kArming;
      BeginHistory();
      inputs_.setZero();
      PublishStep(now);
      break;
    case ProtocolMode::kBatch:
      stage_ = Stage::kCollecting;
      std::fill(has_table_.begin(), has_table_.end(), false);
      BeginHistory();
      break;
  }
  SendStatus();
}

void PlantEndpoint::BeginHistory() {
  const int p = plant_->steps();
  for (int i = 0; i < num_axes_; ++i) {
    positions_[i].resize(p + 1);
    velocities_[i].resize(p + 1);
    applied_[i].resize(p);
    held_[i].assign(p, 0);
  }
  RecordMeasurement();
}

void PlantEndpoint::BeginPlaying(TimePoint now) {
  stage_ = Stage::kPlaying;
  if (options_.mode == ProtocolMode::kBatch && options_.time_scale == 0.0) {
    while (plant_->step() < plant_->steps()) PlayStep();  // as fast as the plant can
    EnterDelivering(now);
    return;
  }
  step_deadline_ = now;  // step 0 now, step k at now + k P
  PlayDueSteps(now);
}

void PlantEndpoint::RecordMeasurement() {
  const std::vector<JointMeasurement> measured = plant_->Measure();
  const int k = plant_->step();
  const bool velocity = plant_->has_velocity();
  for (int i = 0; i < num_axes_; ++i) {
    positions_[i](k) = measured[i].position;
    velocities_[i](k) = velocity ? measured[i].velocity : std::numeric_limits<double>::quiet_NaN();
  }
}

void PlantEndpoint::PlayStep() {
  const int k = plant_->step();
  for (int i = 0; i < num_axes_; ++i) {
    double u;
    if (options_.mode == ProtocolMode::kBatch) {
      u = tables_[i](k);
    } else if (answered_[i]) {
      u = inputs_(i);
    } else {
      // Missed: the actuator keeps what it had, the previous sample's input. (k = 0 cannot
      // miss: the clock starts with every u(0) in.)
      u = applied_[i](k - 1);
      held_[i][k] = 1;
      ++misses_this_rep_[i];
      ++total_misses_;
    }
    applied_[i](k) = u;
    inputs_(i) = u;
  }
  StepPlant();
  RecordMeasurement();
  std::fill(answered_.begin(), answered_.end(), false);
}

void PlantEndpoint::PlayDueSteps(TimePoint now) {
  const Duration each = period();
  while (stage_ == Stage::kPlaying && now >= step_deadline_) {
    lateness_.Record(now - step_deadline_, each);
    PlayStep();
    step_deadline_ += each;  // absolute deadlines: a late step does not delay the next ones
    if (plant_->step() == plant_->steps()) {
      EnterDelivering(now);
    } else if (options_.mode == ProtocolMode::kRealtime) {
      PublishStep(now);
    }
  }
}

void PlantEndpoint::EnterDelivering(TimePoint now) {
  stage_ = Stage::kDelivering;
  std::fill(answered_.begin(), answered_.end(), false);
  std::fill(axis_heard_.begin(), axis_heard_.end(), now);
  for (int i = 0; i < num_axes_; ++i) {
    history_nonces_[i] = NewNonce();
    SendHistory(i);
  }
  retransmit_at_ = now + options_.retransmit_interval;
}

void PlantEndpoint::SendHistory(int axis) {
  axis_history_t history{};
  history.utime = 0;
  history.session = coordinator_.session();
  history.rep = rep_;
  history.num_samples = plant_->steps() + 1;
  history.position.assign(positions_[axis].data(), positions_[axis].data() + positions_[axis].size());
  history.velocity.assign(velocities_[axis].data(),
                          velocities_[axis].data() + velocities_[axis].size());
  history.num_inputs = plant_->steps();
  history.input.assign(applied_[axis].data(), applied_[axis].data() + applied_[axis].size());
  history.held = held_[axis];
  history.nonce = history_nonces_[axis];
  outbox_.SendHistory(axis, history);
}

void PlantEndpoint::StepPlant() {
  for (int i = 0; i < num_axes_; ++i) applied_digests_[i].Add(inputs_(i));
  plant_->Step(inputs_);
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
  plant_status_t status = Status();
  status.session = session;
  status.rep = rep;
  status.state = plant_status_t::REFUSED;
  for (int copy = 0; copy < kRefusalCopies; ++copy) outbox_.SendStatus(status);
}

plant_status_t PlantEndpoint::Status() const {
  plant_status_t status{};
  status.utime = 0;
  status.session = coordinator_.session();
  status.rep = rep_;
  status.step = plant_->step();
  status.state = state_;
  status.ignored_messages = ignored_.total();
  status.retransmissions = retransmissions_;
  status.restarts = restarts_;
  status.num_axes = num_axes_;
  status.misses.assign(misses_this_rep_.begin(), misses_this_rep_.end());
  status.applied_digest.assign(num_axes_, 0);
  if (state_ == plant_status_t::DONE) {
    for (int i = 0; i < num_axes_; ++i) {
      status.applied_digest[i] = static_cast<std::int64_t>(applied_digests_[i].value());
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
