#include "coordinator/repetition_coordinator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "dlc/common/input_digest.h"
#include "dlc/common/tracking_error.h"
#include "dlc/protocol/admission.h"
#include "dlc/protocol/protocol_mode_wire.h"
#include "dlc/protocol/refusal.h"
#include "dlc/protocol/report_message.h"
#include "dlc/common/text_format.h"
#include "dlc/protocol/channels.h"

namespace dlc {

RepetitionCoordinator::RepetitionCoordinator(Run run, Outbox& outbox, Options options,
                                             OnRepetition on_repetition, TimePoint now)
    : RepetitionCoordinator(run, outbox, std::move(options), std::move(on_repetition), now, {}) {}

RepetitionCoordinator::RepetitionCoordinator(
    Run run, Outbox& outbox, Options options, OnRepetition on_repetition, TimePoint now,
    std::vector<std::vector<AxisRepetitionReport>> recorded)
    : run_(run),
      outbox_(outbox),
      options_(std::move(options)),
      on_repetition_(std::move(on_repetition)),
      pending_(run.num_axes),
      reported_(run.num_axes, false),
      early_(run.num_axes),
      done_misses_(run.num_axes, 0),
      done_digests_(run.num_axes, 0),
      unlike_plant_(run.num_axes, 0),
      done_(std::move(recorded)) {
  if (static_cast<int>(done_.size()) > std::max(run_.repetitions, 0)) {
    throw std::invalid_argument("RepetitionCoordinator: " + std::to_string(done_.size()) +
                                " repetitions recorded of a run of " +
                                std::to_string(run_.repetitions));
  }
  for (std::size_t j = 0; j < done_.size(); ++j) {
    bool fits = static_cast<int>(done_[j].size()) == run_.num_axes;
    for (int i = 0; fits && i < run_.num_axes; ++i) {
      fits = done_[j][i].rep == static_cast<int>(j) + 1 && done_[j][i].axis == i;
    }
    if (!fits) {
      throw std::invalid_argument("RepetitionCoordinator: recorded repetition " +
                                  std::to_string(j + 1) + " is not one report per axis of it");
    }
  }
  plant_heard_ = now;
  if (done_.empty()) {
    Enter(run_.repetitions >= 1 ? Phase::kStarting : Phase::kStopping, now);
  } else {
    // Resumed: where the first coordinator was once the last recorded repetition was in.
    rep_ = static_cast<int>(done_.size());
    phase_ = Phase::kEnding;
    Advance(now);
  }
}

bool RepetitionCoordinator::MayFollow(Phase from, Phase to) {
  switch (from) {
    case Phase::kStarting:
      return to == Phase::kRunning || to == Phase::kFailed;
    case Phase::kRunning:
      return to == Phase::kEnding || to == Phase::kFailed;
    case Phase::kEnding:
      return to == Phase::kStarting || to == Phase::kStopping || to == Phase::kFailed;
    case Phase::kStopping:
      return to == Phase::kFinished || to == Phase::kFailed;
    case Phase::kFinished:
    case Phase::kFailed:
      return false;
  }
  return false;
}

void RepetitionCoordinator::TransitionTo(Phase phase, TimePoint now) {
  if (!MayFollow(phase_, phase)) {
    throw std::logic_error("RepetitionCoordinator: no transition from phase " +
                           std::to_string(static_cast<int>(phase_)) + " to " +
                           std::to_string(static_cast<int>(phase)));
  }
  Enter(phase, now);
}

void RepetitionCoordinator::OnPlantStatus(const plant_status_t& message, TimePoint now) {
  if (finished()) return;
  if (!AdmitSession(run_.session, message.session, ignored_)) return;
  if (message.state == plant_status_t::REFUSED) {
    Refuse("plant_server refused the run at repetition " + std::to_string(message.rep) +
           " and quit: its file is of another split (its p, T or protocol.mode differ from this "
           "coordinator's p = " + std::to_string(run_.steps) + ", T = " +
           FormatShortest(run_.sample_time) + " s, " + ToString(run_.mode) +
           "): give every process the files of one dlc split",
           now);
    return;
  }
  if (message.state == plant_status_t::FAILED) {
    plant_failed_ = true;
    Refuse("plant_server stopped the run at repetition " + std::to_string(message.rep) +
           ", sample " + std::to_string(message.step) +
           ": its plant cannot go on (the simulation went unstable; plant_server's error names "
           "the joint); the repetitions before it are kept",
           now);
    return;
  }
  if (!AdmitRep(message.rep, rep_, ignored_)) return;
  plant_heard_ = now;
  plant_status_ = message;
  const bool running = message.state == plant_status_t::RUNNING;
  const bool done = message.state == plant_status_t::DONE;
  if (done) {
    if (message.num_axes == run_.num_axes && message.misses.size() == done_misses_.size() &&
        message.applied_digest.size() == done_digests_.size()) {
      done_misses_ = message.misses;
      done_digests_ = message.applied_digest;
    } else {
      ++ignored_.out_of_range;
      return;
    }
  }
  if (phase_ == Phase::kStarting && (running || done)) TransitionTo(Phase::kRunning, now);
  if (phase_ == Phase::kRunning && done) {
    TransitionTo(Phase::kEnding, now);
    TakeEarlyReports(now);
  }
}

void RepetitionCoordinator::TakeEarlyReports(TimePoint now) {
  std::vector<std::vector<axis_report_t>> early(run_.num_axes);
  early.swap(early_);
  for (int i = 0; i < run_.num_axes; ++i) {
    for (const axis_report_t& message : early[i]) OnReport(i, message, now);
  }
}

void RepetitionCoordinator::OnReport(int axis, const axis_report_t& message, TimePoint now) {
  if (finished()) return;
  if (!AdmitSession(run_.session, message.session, ignored_)) return;
  if (IsRefusal(message)) {
    if (axis >= 0 && axis < run_.num_axes && message.axis == axis) {
      Refuse(DescribeAgentRefusal(axis, message.rep, rep_, RefusedMemorySession(message),
                                  run_.session),
             now);
    } else {
      ++ignored_.out_of_range;
    }
    return;
  }
  if (phase_ != Phase::kEnding || message.rep != rep_) {
    // Batch: an agent reports as soon as it has learned, which may be before the plant's DONE
    // (with the digests the report is checked against) is heard.
    const bool early = run_.mode == ProtocolMode::kBatch && message.rep == rep_ &&
                       (phase_ == Phase::kStarting || phase_ == Phase::kRunning) && axis >= 0 &&
                       axis < run_.num_axes && early_[axis].size() < kEarlyReportsPerAxis;
    if (early) {
      early_[axis].push_back(message);
    } else {
      CountAfterEnd(message.rep, rep_, ignored_);
    }
    return;
  }
  const auto samples = static_cast<std::size_t>(run_.steps) + 1;
  const bool well_formed =
      axis >= 0 && axis < run_.num_axes && message.axis == axis && run_.steps >= 1 &&
      message.num_samples == run_.steps + 1 && message.num_inputs == run_.steps &&
      message.desired.size() == samples && message.output.size() == samples &&
      message.input.size() == samples - 1;
  if (!well_formed) {
    ++ignored_.out_of_range;
    return;
  }
  if (reported_[axis]) {
    ++ignored_.duplicate;
    return;
  }
  AxisRepetitionReport report = FromMessage(message);
  if (const std::string beyond = NonFiniteIn({report}); !beyond.empty()) {
    // The agent's learning ran past what a double holds: no report of this axis will ever do
    // better, so the run stops now (STOP as usual), the repetitions before it kept.
    stopped_by_ = "coordinator: stopped at " + beyond + " (the report of axis_agent " +
                  std::to_string(axis) + " on " + AxisReportChannel(axis) + " carries it)";
    TransitionTo(Phase::kStopping, now);
    return;
  }
  std::optional<AxisRepetitionReport> checked = Checked(std::move(report));
  if (!checked || checked->misses() != done_misses_[axis]) {
    ++ignored_.rejected;
    return;
  }
  // The inputs the agent says it used must be those the plant applied (its DONE's record).
  if (static_cast<int64_t>(InputDigest::Of(checked->input)) != done_digests_[axis]) {
    ++ignored_.rejected;
    ++unlike_plant_[axis];
    return;
  }
  reported_[axis] = true;
  pending_[axis] = std::move(*checked);
  if (!std::all_of(reported_.begin(), reported_.end(), [](bool r) { return r; })) return;

  done_.push_back(pending_);
  if (done_.size() >= 2) KeepWholeOnlyWhatIsPlotted(done_[done_.size() - 2]);
  // The next START first: recording j is off the critical path. Whatever a crash or a power
  // cut takes of j meanwhile, the agents answer again (docs/protocol.md §5.4, §7.5).
  AwaitRecord();
  Advance(now);
  if (on_repetition_) on_repetition_(done_.back());
}

void RepetitionCoordinator::KeepWholeOnlyWhatIsPlotted(
    std::vector<AxisRepetitionReport>& reports) const {
  if (!options_.whole_repetitions || reports.empty()) return;
  const int rep = reports.front().rep;
  const std::vector<int>& whole = *options_.whole_repetitions;
  if (rep == 1 || std::find(whole.begin(), whole.end(), rep) != whole.end()) return;
  for (AxisRepetitionReport& r : reports) {
    r.desired.resize(0);
    r.output.resize(0);
    r.input.resize(0);
    r.held.clear();
    r.held.shrink_to_fit();
  }
}

void RepetitionCoordinator::Advance(TimePoint now) {
  const std::vector<AxisRepetitionReport>& last = done_.back();
  const bool converged =
      run_.tolerance > 0.0 &&
      std::all_of(last.begin(), last.end(), [this](const AxisRepetitionReport& r) {
        return r.max_abs_error < run_.tolerance;
      });
  const std::string beyond = LimitExceeded(last, run_.limits);
  if (!beyond.empty()) {
    // Stopped like a finished run, so that every process exits; failed once STOP is out.
    stopped_by_ = "coordinator: stopped at " + beyond;
    TransitionTo(Phase::kStopping, now);
  } else if (rep_ >= run_.repetitions || converged) {
    TransitionTo(Phase::kStopping, now);
  } else {
    ++rep_;
    TransitionTo(Phase::kStarting, now);
  }
}

std::optional<AxisRepetitionReport> RepetitionCoordinator::Checked(AxisRepetitionReport report) {
  if (!report.desired.allFinite() || !report.output.allFinite() || !report.input.allFinite() ||
      !std::isfinite(report.max_abs_error) || !std::isfinite(report.rms_error)) {
    return std::nullopt;
  }
  const ErrorNorms norms = ErrorNormsOf(TrackingError(report.desired, report.output));
  // The agent computes the same norms with the same function, so in one build they agree to
  // the bit; the margin is for an agent built elsewhere (another summation order for the rms).
  const auto agrees = [](double reported, double computed) {
    return std::abs(reported - computed) <= 1e-10 * std::abs(computed);
  };
  if (!std::isfinite(norms.max_abs) || !std::isfinite(norms.rms) ||
      !agrees(report.max_abs_error, norms.max_abs) || !agrees(report.rms_error, norms.rms)) {
    return std::nullopt;
  }
  // Recorded as computed here: errors.csv never holds a number only the agent vouches for.
  report.max_abs_error = norms.max_abs;
  report.rms_error = norms.rms;
  return report;
}

void RepetitionCoordinator::OnTimer(TimePoint now) {
  if (finished() || now < next_deadline_) return;
  switch (phase_) {
    case Phase::kStarting:
    case Phase::kRunning:
      if (now - plant_heard_ >= options_.peer_timeout) {
        Fail("no reply on " + PlantStatusChannel() + " to START(" + std::to_string(rep_) +
             ") for " + FormatSeconds(options_.peer_timeout) + ": is plant_server running (same " +
             "scenario, same --lcm-url)?",
             now);
        return;
      }
      Publish(repetition_t::START);
      break;
    case Phase::kEnding:
      for (int i = 0; i < run_.num_axes; ++i) {
        if (!reported_[i] && now - phase_since_ >= options_.peer_timeout) {
          Fail("no report on " + AxisReportChannel(i) + " for rep " +
               std::to_string(rep_) + " within " + FormatSeconds(options_.peer_timeout) +
               (unlike_plant_[i] > 0
                    ? ": refused " + std::to_string(unlike_plant_[i]) +
                          " whose inputs are not those the plant applied (its DONE's record): "
                          "a forged report, or an agent and a plant that disagree"
                    : ": is axis_agent --axis " + std::to_string(i) + " running?"),
               now);
          return;
        }
      }
      // Batch said DONE before its histories were acknowledged: a plant restarted since may
      // have lost one an agent still lacks, and START(j) has it play j again (the agents that
      // learned j send the table they played).
      if (run_.mode == ProtocolMode::kBatch) Publish(repetition_t::START);
      AwaitRecord();
      Publish(repetition_t::END);
      break;
    case Phase::kStopping:
      if (stops_sent_ >= options_.stop_repeats) {
        TransitionTo(Phase::kFinished, now);
        return;
      }
      Publish(repetition_t::STOP);
      ++stops_sent_;
      break;
    case Phase::kFinished:
    case Phase::kFailed:
      return;
  }
  next_deadline_ = now + options_.heartbeat;
}

void RepetitionCoordinator::Enter(Phase phase, TimePoint now) {
  phase_ = phase;
  phase_since_ = now;
  switch (phase) {
    case Phase::kStarting:
      plant_heard_ = now;
      std::fill(reported_.begin(), reported_.end(), false);
      for (std::vector<axis_report_t>& early : early_) early.clear();
      Publish(repetition_t::START);
      break;
    case Phase::kRunning:
      break;  // the heartbeat keeps repeating START
    case Phase::kEnding:
      // Batch: the agents report as they learn (docs/protocol.md §7.4); END goes at the first
      // heartbeat only for a report still missing (lost, or of an agent restarted).
      if (run_.mode != ProtocolMode::kBatch) {
        AwaitRecord();
        Publish(repetition_t::END);
      }
      break;
    case Phase::kStopping:
      Publish(repetition_t::STOP);
      stops_sent_ = 1;
      break;
    case Phase::kFinished:
      failure_ = stopped_by_;  // a limit stopped the run: failed once the STOPs are out
      break;
    case Phase::kFailed:
      break;  // failure_ says why (Fail)
  }
  next_deadline_ = now + options_.heartbeat;
}

void RepetitionCoordinator::AwaitRecord() {
  if (options_.before_end_or_next_start) options_.before_end_or_next_start();
}

void RepetitionCoordinator::Publish(int8_t phase) {
  repetition_t message{};
  message.utime = 0;
  message.session = run_.session;
  message.rep = rep_;
  message.steps = run_.steps;
  message.sample_time = run_.sample_time;
  message.mode = WireMode(run_.mode);
  message.phase = phase;
  outbox_.SendRepetition(message);
}

void RepetitionCoordinator::Fail(const std::string& why, TimePoint now) {
  failure_ = "coordinator: " + why;
  TransitionTo(Phase::kFailed, now);
}

void RepetitionCoordinator::Refuse(const std::string& why, TimePoint now) {
  Fail(why, now);
  for (int copy = 0; copy < kRefusalCopies; ++copy) Publish(repetition_t::ABORT);
}

std::string PlantFailureHint() {
  return "the run is over: resuming it would repeat the failure (the same inputs reach the same "
         "sample); lower the servo gains (plant.kp, plant.kd) or the model's timestep, or give "
         "the learning a smaller gain or another learning.rule (dlc analyze predicts it), then "
         "run it again with --force";
}

std::string RepetitionCoordinator::Summary() const {
  return "coordinator: session " + std::to_string(run_.session) + ", repetitions " +
         std::to_string(done_.size()) + ", " + ignored_.ToString() + "; plant: ignored " +
         std::to_string(plant_status_.ignored_messages) + ", retransmissions " +
         std::to_string(plant_status_.retransmissions) + ", restarts " +
         std::to_string(plant_status_.restarts);
}

}  // namespace dlc
