#include "plant_server/plant_endpoint.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "core/text_format.h"
#include "protocol/channels.h"

namespace dlc {

PlantEndpoint::PlantEndpoint(std::unique_ptr<Plant> plant, Outbox& outbox, Options options,
                             TimePoint now)
    : plant_(std::move(plant)),
      outbox_(outbox),
      options_(std::move(options)),
      num_axes_(plant_->num_axes()),
      outputs_(num_axes_),
      inputs_(Eigen::VectorXd::Zero(num_axes_)),
      answered_(num_axes_, false),
      coordinator_(RepetitionChannel(), options_.peer_timeout, now),
      axis_heard_(num_axes_, now),
      restarts_by_axis_(num_axes_, 0) {
  if (options_.session != 0) coordinator_.Pin(options_.session);
}

void PlantEndpoint::OnRepetition(const repetition_t& message, TimePoint now) {
  if (finished()) return;
  // Only a START can open a session (an END or STOP of a run we never saw is not ours), and
  // only one this plant can run: before the session is known, a START of another p or T may be
  // anybody's (it is remembered for the failure message); in our session it is a wrong setup.
  const bool opens = message.phase == repetition_t::START;
  const bool fits = message.steps == plant_->steps() && message.sample_time == plant_->sample_time();
  if (opens && !coordinator_.bound() && !coordinator_.pinned() && (!fits || message.rep < 1)) {
    if (!fits) unfit_start_ = SamplingMismatch(message);
    ++ignored_.out_of_range;
    return;
  }
  if (!coordinator_.Admit(message.session, opens, now)) {
    ++ignored_.foreign_session;
    return;
  }
  switch (message.phase) {
    case repetition_t::START:
      if (!fits) {
        Fail(SamplingMismatch(message));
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
    default:
      ++ignored_.out_of_range;
  }
}

void PlantEndpoint::OnInput(int axis, const axis_input_t& message, TimePoint now) {
  if (finished()) return;
  if (axis < 0 || axis >= num_axes_) {
    ++ignored_.out_of_range;
    return;
  }
  if (!coordinator_.IsOurs(message.session)) {
    ++ignored_.foreign_session;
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
  const int k = plant_->step();
  if (message.step < k) {
    ++ignored_.stale;
    return;
  }
  if (message.step > k) {
    ++ignored_.out_of_range;
    return;
  }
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
    plant_->Step(inputs_);
    PublishStep(now);
  } else {
    state_ = plant_status_t::DONE;
    SendStatus();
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
  for (int i = 0; i < num_axes_; ++i) {
    if (!answered_[i] && now - axis_heard_[i] >= options_.peer_timeout) {
      Fail("no reply on " + AxisInputChannel(i) + " to rep " + std::to_string(rep_) +
           " step " + std::to_string(plant_->step()) + " for " + FormatSeconds(options_.peer_timeout) +
           ": is axis_agent --axis " + std::to_string(i) + " running?");
      return;
    }
  }
  if (now >= retransmit_at_) {
    for (int i = 0; i < num_axes_; ++i) {
      if (!answered_[i]) {
        outbox_.SendOutput(i, outputs_[i]);
        ++retransmissions_;
      }
    }
    retransmit_at_ = now + options_.retransmit_interval;
  }
}

PlantEndpoint::TimePoint PlantEndpoint::next_deadline() const {
  TimePoint deadline = coordinator_.deadline();
  if (coordinator_.bound() && state_ == plant_status_t::RUNNING) {
    deadline = std::min(deadline, retransmit_at_);
    for (int i = 0; i < num_axes_; ++i) {
      if (!answered_[i]) deadline = std::min(deadline, axis_heard_[i] + options_.peer_timeout);
    }
  }
  return deadline;
}

void PlantEndpoint::StartRepetition(int rep, TimePoint now) {
  rep_ = rep;
  state_ = plant_status_t::RUNNING;
  plant_->Reset();
  std::fill(axis_heard_.begin(), axis_heard_.end(), now);
  PublishStep(now);
  SendStatus();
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
    answered_[i] = false;
    outbox_.SendOutput(i, out);
  }
  retransmit_at_ = now + options_.retransmit_interval;
}

void PlantEndpoint::SendStatus() {
  plant_status_t status;
  status.utime = 0;
  status.session = coordinator_.session();
  status.rep = rep_;
  status.step = plant_->step();
  status.state = state_;
  status.ignored_messages = ignored_.total();
  status.retransmissions = retransmissions_;
  status.restarts = restarts_;
  outbox_.SendStatus(status);
}

void PlantEndpoint::Fail(const std::string& why) { failure_ = "plant_server: " + why; }

std::string PlantEndpoint::SamplingMismatch(const repetition_t& message) const {
  return "the coordinator runs p = " + std::to_string(message.steps) + " samples of T = " +
         FormatShortest(message.sample_time) + " s, this plant p = " +
         std::to_string(plant_->steps()) + " of T = " + FormatShortest(plant_->sample_time()) +
         " s: give every process the files of one dlc split (or the same scenario and --set "
         "options)";
}

std::string PlantEndpoint::Summary() const {
  return "plant_server: session " + std::to_string(coordinator_.session()) + ", last rep " +
         std::to_string(rep_) + ", " + ignored_.ToString() + ", retransmissions " +
         std::to_string(retransmissions_) + ", repetitions restarted " + std::to_string(restarts_) + " (most in one repetition " +
         std::to_string(most_restarts_in_a_rep_) + ")";
}

}  // namespace dlc
