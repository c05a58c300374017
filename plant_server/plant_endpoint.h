#pragma once

#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "dlc/common/input_digest.h"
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

namespace dlc {

/// The plant's side of the repetition protocol, as a plain class: decoded messages in, messages
/// out through an Outbox, time given by the caller. plant_server's main wires it to LCM.
///
/// State machine of protocol.mode lockstep (session s is Options::session when given, else
/// adopted from the first START on DLC_REPETITION):
///
///   IDLE --START(s,j)--> RUNNING(j, k=0): Reset(); publish AXIS<i>_OUTPUT(j,0) for every i
///   RUNNING(j,k) --AXIS<i>_INPUT(j,k)--> store u_i(k); once every axis has answered step k:
///        k < p: Step(u(k)), k+1, publish every AXIS<i>_OUTPUT(j,k+1)
///        k = p: (the answers are acks: every agent has all of rep j's outputs) --> DONE(j)
///   RUNNING(j,k) --AXIS<i>_INPUT(j,k,restart)--> RUNNING(j,0): an agent was restarted and lost
///        part of rep j; its input for j is unchanged, so running j again gives the same result.
///        More than Options::max_restarts_per_repetition of them in one repetition end the
///        endpoint with failure() naming the axis (a restart costs a whole repetition, so an
///        unbounded number is a denial of service, not a recovery)
///   RUNNING(j,k) --retransmit timer--> AXIS<i>_OUTPUT(j,k) again for every axis not answered
///   DONE(j) --START(s,j+1)--> RUNNING(j+1, 0)
///   any --STOP(s)--> stopped()
///
/// protocol.mode realtime: the plant steps on its clock, not on the inputs. With period
/// P = T * time_scale:
///   START(j): Reset(); publish every AXIS<i>_OUTPUT(j, 0), again every retransmit interval
///        until every axis answered it: like a robot at its start pose, the motion starts once
///        every joint has its first input (and every agent has heard of the run). At that
///        time t0 the clock starts:
///   at t0 + k P, k = 0..p-1: u_i(k) = the AXIS<i>_INPUT(j, k) heard by then, or else u_i(k-1)
///        held and counted as a miss of axis i; Step(u(k)); publish AXIS<i>_OUTPUT(j, k+1). So
///        each input has one period from its output's publication. Inputs for an earlier step
///        come too late and are counted stale.
///   after step p: publish AXIS<i>_HISTORY(j) (y, the applied u, which were held) to every axis,
///        again every retransmit interval until AXIS<i>_INPUT(j, p) acknowledges it --> DONE(j)
/// protocol.mode batch: no per-sample traffic.
///   START(j): Reset(); wait for every AXIS<i>_TABLE(j) (the agents send it again at every
///        repeated START, so a lost table comes again); then play it, on the clock as above
///        (time_scale > 0, step k at t0 + k P from the last table's arrival t0) or at once
///        (time_scale 0); then the histories as in realtime.
///   A table again while the histories wait for acknowledgement: that agent lacks its history
///   (lost, or the agent was restarted): it is sent again at once.
/// The clocked steps' lateness (how long after t0 + (k+1) P each ran) is kept for the run
/// (timing()); a step a whole period late is an overrun.
///
/// Every START/END that is not new (the coordinator's heartbeat) is answered with PLANT_STATUS,
/// so a lost status is recovered. Messages of another session, an earlier repetition or step
/// (stale), a step already answered (duplicate) or a later one (out of range) change nothing and
/// are counted; so is an input whose u is not finite (it does not count as hearing the axis).
/// A peer silent for `peer_timeout` (no DLC_REPETITION at all, or no AXIS<i>_INPUT
/// while the plant waits for it) ends the endpoint with failure() naming the channel.
///
/// Refusals (dlc/protocol/refusal.h): a START of our session that this plant cannot run (another
/// p, T or mode), or, before any session, such STARTs alone for kUnfitStartGrace, end it with
/// failure() and PLANT_STATUS REFUSED to that START's coordinator; an agent's refusal
/// (AXIS<i>_INPUT restart = REFUSE) or the coordinator's ABORT of our session end it with
/// failure() naming who refused.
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

  int8_t state() const { return state_; }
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
  const std::vector<int>& misses_this_repetition() const { return misses_this_rep_; }
  /// How late the clocked steps ran (realtime; batch with time_scale > 0).
  const LatenessStats& timing() const { return lateness_; }
  /// One line for the log at exit: counters.
  std::string Summary() const;

 private:
  // Where a running repetition is. kLockstep: waiting for step k's inputs. kArming (realtime):
  // waiting for every axis's u(0). kCollecting (batch): waiting for the tables. kPlaying
  // (realtime, batch): stepping on the clock. kDelivering (realtime, batch): the histories
  // sent, waiting for their acknowledgements.
  enum class Stage { kLockstep, kArming, kCollecting, kPlaying, kDelivering };

  // False, counting why, for a message of an axis the plant has not or of another session (or
  // when the endpoint has finished).
  bool IsForUs(int axis, int64_t session);
  void StartRepetition(int rep, TimePoint now);
  void PublishStep(TimePoint now);
  // Measures the current step into the repetition's history (realtime, batch).
  void RecordMeasurement();
  // Sizes the repetition's history and records y(0).
  void BeginHistory();
  // Starts the clock (realtime once every u(0) is in; batch once every table is) and plays the
  // steps due: step 0 at once.
  void BeginPlaying(TimePoint now);
  // One step of a played repetition: the inputs the mode gives sample k (table, heard or held).
  void PlayStep();
  // The clocked steps due at `now`, each timed against its deadline.
  void PlayDueSteps(TimePoint now);
  void EnterDelivering(TimePoint now);
  void SendHistory(int axis);
  // True in the stages whose unanswered messages are sent again every retransmit interval.
  bool Retransmits() const;
  // True while the repetition waits for something from `axis`, which may time out.
  bool WaitingFor(int axis) const;
  std::string WaitDescription(int axis) const;
  Duration period() const;
  void SendStatus();
  plant_status_t Status() const;
  // Fail, and tell the coordinator of `session` (PLANT_STATUS REFUSED of `rep`,
  // dlc/protocol/refusal.h): this plant cannot run the run it hears.
  void Refuse(const std::string& why, int64_t session, int rep);
  // How long STARTs that this plant cannot run (another p, T or mode) may go on, before any it
  // can, until it refuses them: longer than any delayed copy, far shorter than a peer timeout.
  static constexpr Duration kUnfitStartGrace = std::chrono::milliseconds(500);
  // Applies inputs_ for one step, keeping the record of what each axis got.
  void StepPlant();
  // A fresh non-zero nonce for an output or a history.
  std::int64_t NewNonce();
  // Whether `message` answers the output (or, for a history's ack, the history) this plant
  // sent `axis` last; counts it as unbound if not.
  bool AnswersOurs(int axis, const axis_input_t& message, bool history_ack);
  void Fail(const std::string& why);
  // This plant's p, T and mode, which every START must fit (dlc/protocol/admission.h).
  RunShape Shape() const;

  std::unique_ptr<Plant> plant_;
  Outbox& outbox_;
  Options options_;
  int num_axes_;

  int8_t state_ = plant_status_t::IDLE;
  int rep_ = 0;
  std::vector<axis_output_t> outputs_;  // this step's message per axis, for retransmission
  std::vector<std::int64_t> history_nonces_;  // this repetition's history per axis
  std::mt19937_64 nonces_;              // never 0 (NewNonce): unpredictable to other hosts
  Eigen::VectorXd inputs_;              // u_i(k) received so far
  std::vector<bool> answered_;          // axis i answered step k
  TimePoint retransmit_at_;
  CoordinatorWatch coordinator_;        // the run's session; is the coordinator alive?
  std::vector<TimePoint> axis_heard_;   // last useful AXIS<i>_INPUT, or start of the wait

  Stage stage_ = Stage::kLockstep;
  TimePoint step_deadline_;             // kPlaying: when step k is applied
  std::vector<Eigen::VectorXd> positions_, velocities_;  // y(0..p) by axis (realtime, batch)
  std::vector<Eigen::VectorXd> applied_;                 // u(0..p-1) by axis, as applied
  std::vector<std::vector<int8_t>> held_;                // by axis and sample
  std::vector<Eigen::VectorXd> tables_;                  // batch: each axis's table
  std::vector<bool> has_table_;
  std::vector<int> misses_this_rep_;
  std::vector<InputDigest> applied_digests_;  // rep's inputs as applied, by axis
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
