#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dlc/common/axis_report.h"
#include "dlc/common/protocol_mode.h"
#include "dlc/common/run_limits.h"
#include "dlc/records/run_spec.h"
#include "dlc/protocol/outboxes.h"
#include "dlc/protocol/protocol_counters.h"
#include "dlc/axis_report_t.hpp"
#include "dlc/plant_status_t.hpp"
#include "dlc/repetition_t.hpp"

namespace dlc {

/// The coordinator's side of the protocol, as a plain class (no LCM). It says when a
/// repetition starts and ends and collects the agents' reports; it knows nothing of dynamics or
/// learning, and does the same in every protocol mode. A state machine: one Phase, moved only
/// by TransitionTo along the table MayFollow, drawn with its triggers in
/// docs/architecture.md#the-coordinators-state-machine. In short, for j = 1, 2, ...: START(j)
/// until the plant runs j (kStarting) and says DONE (kRunning), END(j) until every axis's
/// report is in (kEnding), then START(j+1) and on_repetition(reports), or STOP
/// `stop_repeats` times (kStopping) after `repetitions` repetitions, when every axis's
/// max_abs_error < tolerance (tolerance > 0), or beyond Run::limits; then kFinished.
///
/// Messages of another session, another repetition, duplicates and malformed reports are
/// ignored and counted. A report is checked before it is recorded: one holding a number that
/// is not finite (NonFiniteIn: learning diverged) stops the run at once, kStopping and then
/// failure() naming the repetition and the axis; its max|e| and rms must be the ones its own y*
/// and y give (ErrorNormsOf, the learner's function); one that is not is counted as rejected
/// and the axis stays unreported. So is one whose held inputs are not as many as the misses the
/// plant counted for that axis (PLANT_STATUS DONE). No PLANT_STATUS for `peer_timeout`
/// (kStarting, kRunning) or a report missing for `peer_timeout` (kEnding) ends it (kFailed)
/// with failure() naming the channel. A refusal of our session (PLANT_STATUS REFUSED or FAILED,
/// the plant's simulation gone unstable; or an
/// AXIS<i>_REPORT without samples: dlc/protocol/refusal.h), in any phase, ends it at once
/// (kFailed) with failure() naming the process and why, after publishing ABORT so that every
/// other process ends too.
/// What to do after the plant stopped a run (RepetitionCoordinator::plant_failed()), instead
/// of resuming it: what makes a simulation go unstable, and running it afresh (--force).
std::string PlantFailureHint();

class RepetitionCoordinator {
 public:
  using TimePoint = ProtocolClock::time_point;
  using Duration = ProtocolClock::duration;

  using Outbox = CoordinatorOutbox;

  struct Options {
    Duration heartbeat = std::chrono::milliseconds(50);
    Duration peer_timeout = std::chrono::seconds(10);
    int stop_repeats = 5;
    /// When set, repetitions() keeps whole (samples, inputs, held flags) only repetition 1,
    /// these and the latest; of the others only rep, axis, max|e| and rms, what the final
    /// plots need. Once each repetition is persisted (OnRepetition), its samples need not stay
    /// in memory: a long run's memory then stays flat. Unset: every repetition whole.
    std::optional<std::vector<int>> whole_repetitions;
    /// When set, called just before every END and before the START of the next repetition (or
    /// the first STOP) is published: what must be complete before an agent may learn beyond
    /// the repetition before this one (its record, when on_repetition hands it to another
    /// thread: docs/protocol.md §5.4; lock-step agents learn at END). What it throws ends the
    /// call that published.
    std::function<void()> before_end_or_next_start;
  };

  /// What the coordinator runs (dlc/records/run_spec.h: the journal records it too).
  using Run = RunSpec;

  /// Where the run is (rep() = j).
  enum class Phase {
    kStarting,  ///< START(j) every heartbeat until PLANT_STATUS(j, RUNNING or DONE)
    kRunning,   ///< START(j) every heartbeat (the plant answers each with its status, so a
                ///< lost DONE is recovered; restarted agents learn the session) until DONE(j)
    kEnding,    ///< END(j) every heartbeat until every AXIS<i>_REPORT(j) is in (batch: from
                ///< the first heartbeat on, the agents report as they learn)
    kStopping,  ///< STOP, stop_repeats times one heartbeat apart
    kFinished,  ///< ended on its own terms (failure() set when a limit stopped it)
    kFailed,    ///< failure(): a silent peer or a refusal
  };
  /// Whether the coordinator may go from phase `from` to `to`: the one table of its
  /// transitions (kFinished and kFailed lead nowhere).
  static bool MayFollow(Phase from, Phase to);

  /// Called with each repetition's reports once every axis's is in, right after the START of
  /// the next repetition (or the first STOP) is published, so that recording it (RunJournal)
  /// overlaps the plant's next repetition. A crash or a power cut before the record is on
  /// disk takes only what the agents answer again from their saved reports (docs/protocol.md
  /// §5.4, §7.5).
  using OnRepetition = std::function<void(const std::vector<AxisRepetitionReport>&)>;

  /// Publishes START(1) at once.
  RepetitionCoordinator(Run run, Outbox& outbox, Options options, OnRepetition on_repetition,
                        TimePoint now);
  /// Resumes a run whose first `recorded.size()` repetitions are recorded (a coordinator
  /// restarted from its RunJournal): publishes START(recorded.size() + 1) at once, or enters
  /// STOPPING when the last recorded repetition ended the run (the repetitions are done, every
  /// axis is below the tolerance or beyond a limit), exactly as the first coordinator would
  /// have. The plant answers a START of the repetition it is at, and the agents answer END(j)
  /// with the report they saved, so nothing of the repetition being run is lost.
  /// on_repetition is not called for the recorded ones. Throws std::invalid_argument unless
  /// recorded[j] holds run.num_axes reports of repetition j + 1, axes in order, and there are at
  /// most run.repetitions.
  RepetitionCoordinator(Run run, Outbox& outbox, Options options, OnRepetition on_repetition,
                        TimePoint now, std::vector<std::vector<AxisRepetitionReport>> recorded);

  void OnPlantStatus(const plant_status_t& message, TimePoint now);
  /// An AXIS<axis>_REPORT message (the channel's axis).
  void OnReport(int axis, const axis_report_t& message, TimePoint now);
  void OnTimer(TimePoint now);
  TimePoint next_deadline() const { return next_deadline_; }

  Phase phase() const { return phase_; }
  int rep() const { return rep_; }
  bool finished() const { return phase_ == Phase::kFinished || phase_ == Phase::kFailed; }
  const std::string& failure() const { return failure_; }
  /// True when the plant stopped the run (PLANT_STATUS FAILED: its simulation went unstable).
  /// Resuming would only repeat that: the same inputs reach the same sample (PlantFailureHint).
  bool plant_failed() const { return plant_failed_; }
  /// Every completed repetition's reports, [rep-1][axis].
  /// Every recorded repetition's reports (see Options::whole_repetitions).
  const std::vector<std::vector<AxisRepetitionReport>>& repetitions() const { return done_; }
  const IgnoredMessages& ignored() const { return ignored_; }
  /// The plant's last status (its own counters), for the summary at exit.
  const plant_status_t& plant_status() const { return plant_status_; }
  std::string Summary() const;

 private:
  /// `report` with the errors computed from its samples, or nothing when a number is not
  /// finite or the reported errors are not those of the samples (to 1e-10, relative).
  /// Precondition: desired and output have run_.steps + 1 >= 2 samples.
  static std::optional<AxisRepetitionReport> Checked(AxisRepetitionReport report);
  // Batch: the reports of rep_ heard before its DONE (kept in early_), checked now that DONE's
  // digests are here, as if they came in kEnding.
  void TakeEarlyReports(TimePoint now);
  // After repetition rep_ is recorded (done_.back()): kStopping when it ends the run, else
  // kStarting of rep_ + 1.
  void Advance(TimePoint now);
  // Options::whole_repetitions: drops a no longer latest repetition's samples unless plotted.
  void KeepWholeOnlyWhatIsPlotted(std::vector<AxisRepetitionReport>& reports) const;
  void Publish(int8_t phase);
  // Options::before_end_or_next_start, when set.
  void AwaitRecord();
  // Every change of phase: checks MayFollow (std::logic_error otherwise, a bug), then Enter.
  void TransitionTo(Phase phase, TimePoint now);
  // The phase's entry action (what it publishes at once); also the constructor's first phase.
  void Enter(Phase phase, TimePoint now);
  void Fail(const std::string& why, TimePoint now);
  // A peer refused the run (dlc/protocol/refusal.h): Fail, and ABORT to every process, which then
  // ends at once instead of after its timeout.
  void Refuse(const std::string& why, TimePoint now);

  Run run_;
  Outbox& outbox_;
  Options options_;
  OnRepetition on_repetition_;

  Phase phase_ = Phase::kStarting;
  int rep_ = 1;
  TimePoint next_deadline_;
  TimePoint phase_since_;
  TimePoint plant_heard_;
  int stops_sent_ = 0;
  std::vector<AxisRepetitionReport> pending_;  // this repetition's reports, by axis
  std::vector<bool> reported_;
  // Batch: reports of rep_ heard before DONE(rep_), by axis, at most kEarlyReportsPerAxis each.
  std::vector<std::vector<axis_report_t>> early_;
  static constexpr std::size_t kEarlyReportsPerAxis = 4;
  std::vector<int32_t> done_misses_;  // the plant's misses by axis, from its DONE(rep_)
  std::vector<int64_t> done_digests_;  // the plant's record of each axis's inputs, likewise
  std::vector<long> unlike_plant_;     // reports refused for inputs unlike that record, by axis
  std::vector<std::vector<AxisRepetitionReport>> done_;
  plant_status_t plant_status_{};
  std::string failure_;
  bool plant_failed_ = false;
  std::string stopped_by_;  // a limit: failure() once the STOPs are sent
  IgnoredMessages ignored_;
};

}  // namespace dlc
