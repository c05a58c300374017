#pragma once

#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "dlc/common/lateness_stats.h"
#include "dlc/common/protocol_mode.h"
#include "dlc/protocol/admission.h"
#include "dlc/protocol/coordinator_watch.h"
#include "dlc/protocol/outboxes.h"
#include "dlc/protocol/protocol_counters.h"
#include "dlc/axis_history_t.hpp"
#include "dlc/axis_input_t.hpp"
#include "dlc/axis_output_t.hpp"
#include "dlc/axis_table_t.hpp"
#include "dlc/plant_status_t.hpp"
#include "dlc/repetition_t.hpp"
#include "dlc/plants/plant.h"
#include "plant_server/clocked_player.h"
#include "plant_server/repetition_tape.h"

namespace dlc {

/// The plant's side of the repetition protocol, as a plain class: decoded messages in, messages
/// out through an Outbox, time given by the caller. plant_server's main wires it to LCM.
///
/// Its state machine (the stages, what moves the plant from one to the next in each
/// protocol.mode, and what it sends on the way) is drawn once, in docs/architecture.md,
/// "The plant's state machine"; Stage below names the stages and TransitionTo holds every
/// transition. What differs between the modes lives in the stages each mode passes through and
/// in two objects: the repetition tape (RepetitionTape: the inputs by axis and sample, written
/// per sample in lock-step and realtime, per table in batch, played the same way in every
/// mode) and the clocked player (ClockedPlayer: step k at t0 + k P; realtime, and batch with
/// time_scale > 0). The clocked steps' lateness is kept for the run (timing()); a step a whole
/// period late is an overrun.
///
/// What is admitted (dlc/protocol/admission.h): messages of another session, an earlier
/// repetition or step (stale), a step already answered (duplicate) or a later one (out of
/// range) change nothing and are counted; so is an input whose u is not finite (it does not
/// count as hearing the axis). Every START that is not new (the coordinator's heartbeat) is
/// answered with PLANT_STATUS, so a lost status is recovered. A peer silent for
/// `peer_timeout` (no DLC_REPETITION at all, or no AXIS<i>_INPUT while the plant waits for it)
/// ends the endpoint with failure() naming the channel.
///
/// Refusals (dlc/protocol/refusal.h): a START of our session that this plant cannot run (another
/// p, T or mode), or, before any session, such STARTs alone for kUnfitStartGrace, end it with
/// failure() and PLANT_STATUS REFUSED to that START's coordinator; an agent's refusal
/// (AXIS<i>_INPUT restart = REFUSE) or the coordinator's ABORT of our session end it with
/// failure() naming who refused. A step the plant cannot take (Plant::Step throws
/// PlantFailure: its simulation went unstable) ends it with failure() naming the repetition,
/// the sample and PlantFailure's line, and PLANT_STATUS FAILED of that repetition and sample.
class PlantEndpoint {
 public:
  using TimePoint = ProtocolClock::time_point;
  using Duration = ProtocolClock::duration;

  using Outbox = PlantOutbox;

  struct Options {
    Duration retransmit_interval = std::chrono::milliseconds(20);
    Duration peer_timeout = std::chrono::seconds(10);
    /// Non-zero: the run's session, given up front; no other session is ever adopted.
    int64_t session = 0;
    /// Restart requests accepted per repetition (all axes); one more ends the endpoint with
    /// failure(). A killed agent needs about one per kill: repetition_coordinator_test's agent,
    /// killed after 1 % of all deliveries (400 kills in 32 repetitions), needed up to 33 in one
    /// repetition. A sender asking at every step (64,590 re-runs in 25 s before this bound) is
    /// stopped after 100.
    int max_restarts_per_repetition = 100;
    /// protocol.mode, checked against every repetition_t: a run of another mode is refused.
    ProtocolMode mode = ProtocolMode::kLockstep;
    /// The clock's period is T * time_scale (protocol.time_scale). Realtime needs > 0; batch
    /// plays at once with 0; lockstep has no clock.
    double time_scale = 1.0;
  };

  /// `plant` must outlive nothing: the endpoint owns it. `outbox` must outlive the endpoint.
  PlantEndpoint(std::unique_ptr<Plant> plant, Outbox& outbox, Options options, TimePoint now);

  void OnRepetition(const repetition_t& message, TimePoint now);
  /// An AXIS<axis>_INPUT message (the channel's axis, not a field of the message).
  void OnInput(int axis, const axis_input_t& message, TimePoint now);
  /// An AXIS<axis>_TABLE message (batch).
  void OnTable(int axis, const axis_table_t& message, TimePoint now);
  /// Call at (or after) next_deadline(): retransmissions and peer timeouts.
  void OnTimer(TimePoint now);
  TimePoint next_deadline() const;

  bool stopped() const { return stopped_; }
  /// Non-empty when the endpoint gave up (a peer timed out); the process should exit non-zero.
  const std::string& failure() const { return failure_; }
  bool finished() const { return stopped_ || !failure_.empty(); }

  /// PLANT_STATUS's state: IDLE before the first repetition, DONE once the current one is
  /// complete (batch: once its histories are out, while their acknowledgements may still be
  /// missing), RUNNING in between (StatusOf).
  int8_t state() const;
  int rep() const { return rep_; }
  int step() const { return plant_->step(); }
  int64_t session() const { return coordinator_.session(); }
  const IgnoredMessages& ignored() const { return ignored_; }
  int64_t retransmissions() const { return retransmissions_; }
  /// Repetitions run again from step 0 (restart requests accepted), in all / in the current one.
  int64_t restarts() const { return restarts_; }
  int restarts_this_repetition() const { return restarts_this_rep_; }
  /// Inputs that missed their deadline (realtime), in all and by axis in the current repetition.
  int64_t misses() const { return total_misses_; }
  const std::vector<int>& misses_this_repetition() const { return tape_.misses(); }
  /// How late the clocked steps ran (realtime; batch with time_scale > 0).
  const LatenessStats& timing() const { return lateness_; }
  /// One line for the log at exit: counters.
  std::string Summary() const;

  /// The stages of the plant (docs/architecture.md, "The plant's state machine"; the table of
  /// transitions in docs/protocol.md is generated from MayFollow). A repetition starts in the
  /// first stage of the mode (lock-step kStepping, realtime kArming, batch kCollecting) and
  /// ends in kDone. finished() (stopped or failed) ends every stage.
  enum class Stage {
    kIdle,            ///< no repetition yet
    kStepping,        ///< lock-step: waiting for every axis's answer to output k (at k = p: acks)
    kArming,          ///< realtime: outputs of step 0 sent, waiting for every u(0)
    kPlayingLive,     ///< realtime: on the clock, with what arrives in time, outputs every step
    kCollecting,      ///< batch: waiting for every axis's table
    kPlayingTables,   ///< batch: the tables played, on the clock or at once
    kDelivering,      ///< realtime, batch: the histories sent, waiting for their acks (batch
                      ///< says DONE here already, and the next START ends it too)
    kDone,            ///< the repetition complete: every agent has all of it
  };
  /// PLANT_STATUS's state of a stage: IDLE, DONE, or RUNNING for the stages in between.
  static int8_t StatusOf(Stage stage);
  /// True when `to` may follow `from` (the one table of transitions).
  static bool MayFollow(Stage from, Stage to);

 private:
  // The first stage of a repetition in this plant's mode.
  Stage FirstStage() const;
  // Every transition: checks it against MayFollow (a programming error otherwise) and does
  // what entering `next` does. Entering a first stage starts repetition rep_ from step 0.
  void TransitionTo(Stage next, TimePoint now);
  bool Running() const { return stage_ != Stage::kIdle && stage_ != Stage::kDone; }
  bool Playing() const { return stage_ == Stage::kPlayingLive || stage_ == Stage::kPlayingTables; }
  // Batch says DONE on entering kDelivering (docs/protocol.md §6.7): its agents report as they
  // learn, and the coordinator's next START (every report of the repetition accepted) ends the
  // delivering as the last acknowledgement would.
  bool SaysDoneWhileDelivering() const { return options_.mode == ProtocolMode::kBatch; }

  // False, counting why, for a message of an axis the plant has not or of another session (or
  // when the endpoint has finished).
  bool IsForUs(int axis, int64_t session);
  // A START of our session that fits this plant: a new repetition, a heartbeat or a stray.
  void OnStart(const repetition_t& message, TimePoint now);
  // An AXIS<i>_INPUT of the running repetition, by stage.
  void OnAnswer(int axis, const axis_input_t& message, TimePoint now);   // kStepping
  void OnLiveInput(int axis, const axis_input_t& message, TimePoint now);  // kArming, kPlayingLive
  void OnHistoryAck(int axis, const axis_input_t& message, TimePoint now);  // kDelivering
  // An agent's restart request: rep_ again from step 0 (or failure() past the bound).
  void OnRestartRequest(int axis, TimePoint now);
  // The checks an answer passes before it counts (its nonce, a finite u); then the axis counts
  // as heard. False, counted, otherwise.
  bool AcceptAnswer(int axis, const axis_input_t& message, bool history_ack, TimePoint now);
  // True for the first answer of `axis` to what it was sent last; a second is a duplicate.
  bool FirstAnswer(int axis);
  bool AllAnswered() const;
  // Publishes every axis's output of the current step, unanswered.
  void PublishStep(TimePoint now);
  // Plays the current sample from the tape (RepetitionTape::Apply) and measures the next.
  void PlayStep();
  // The clocked steps due at `now`, each timed against its deadline; after the last,
  // kDelivering.
  void PlayDueSteps(TimePoint now);
  void SendHistory(int axis);
  // True in the stages whose unanswered messages are sent again every retransmit interval.
  bool Retransmits() const;
  // True while the repetition waits for something from `axis`, which may time out.
  bool WaitingFor(int axis) const;
  std::string WaitDescription(int axis) const;
  void SendStatus();
  plant_status_t Status() const;
  // Fail, and tell the coordinator of `session` (PLANT_STATUS REFUSED of `rep`,
  // dlc/protocol/refusal.h): this plant cannot run the run it hears.
  void Refuse(const std::string& why, int64_t session, int rep);
  // Sends the coordinator of `session` kRefusalCopies of PLANT_STATUS `state` (REFUSED or
  // FAILED) of `rep`, at the current step.
  void TellCoordinator(int8_t state, int64_t session, int rep);
  // How long STARTs that this plant cannot run (another p, T or mode) may go on, before any it
  // can, until it refuses them: longer than any delayed copy, far shorter than a peer timeout.
  static constexpr Duration kUnfitStartGrace = std::chrono::milliseconds(500);
  // A fresh non-zero nonce for an output or a history.
  std::int64_t NewNonce();
  // Whether `message` answers the output (or, for a history's ack, the history) this plant
  // sent `axis` last; counts it as unbound if not.
  bool AnswersOurs(int axis, const axis_input_t& message, bool history_ack);
  // A table of p finite inputs, or nullopt with the reason counted.
  std::optional<Eigen::Map<const Eigen::VectorXd>> CheckedTable(const axis_table_t& message);
  void KeepTableAhead(int axis, const Eigen::VectorXd& table);
  // Into the tape of a repetition just started: the tables heard ahead of its START.
  void TakeTablesAhead(TimePoint now);
  void Fail(const std::string& why);
  // This plant's p, T and mode, which every START must fit (dlc/protocol/admission.h).
  RunShape Shape() const;

  std::unique_ptr<Plant> plant_;
  Outbox& outbox_;
  Options options_;
  int num_axes_;

  Stage stage_ = Stage::kIdle;
  int rep_ = 0;
  RepetitionTape tape_;                 // rep_'s inputs, as they come in and as applied
  std::optional<ClockedPlayer> clock_;  // realtime; batch with time_scale > 0
  std::vector<axis_output_t> outputs_;  // this step's message per axis, for retransmission
  std::vector<std::int64_t> history_nonces_;  // this repetition's history per axis
  // Batch: per axis, the nonce of the last repetition's history whose acknowledgement the next
  // START overtook (0: none due); that acknowledgement is taken without being counted.
  std::vector<std::int64_t> overtaken_acks_;
  // Batch: the tables of rep_ + 1 heard while rep_ is delivered or done (each agent sends its
  // next table right after its report), by axis, kept for the next START; empty: none heard.
  std::vector<Eigen::VectorXd> tables_ahead_;
  std::mt19937_64 nonces_;              // never 0 (NewNonce): unpredictable to other hosts
  std::vector<bool> answered_;          // axis i answered what it was sent last
  TimePoint retransmit_at_;
  CoordinatorWatch coordinator_;        // the run's session; is the coordinator alive?
  std::vector<TimePoint> axis_heard_;   // last useful AXIS<i>_INPUT, or start of the wait
  int64_t total_misses_ = 0;
  LatenessStats lateness_;

  bool stopped_ = false;
  std::string failure_;
  std::string unfit_start_;  // the last START of another p or T heard before the session
  std::optional<TimePoint> unfit_since_;  // when the first such START was heard
  IgnoredMessages ignored_;
  int64_t retransmissions_ = 0;
  int64_t restarts_ = 0;
  int restarts_this_rep_ = 0;       // of rep_
  std::vector<int> restarts_by_axis_;  // of rep_, by the axis that asked
  int most_restarts_in_a_rep_ = 0;  // the largest restarts_this_rep_ so far
};

}  // namespace dlc
