#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "protocol/coordinator_watch.h"
#include "protocol/outboxes.h"
#include "protocol/protocol_counters.h"
#include "dlc/axis_input_t.hpp"
#include "dlc/axis_output_t.hpp"
#include "dlc/plant_status_t.hpp"
#include "dlc/repetition_t.hpp"
#include "plant_server/plant.h"

namespace dlc {

/// The plant's side of the lock-step repetition protocol, as a plain class: decoded messages in,
/// messages out through an Outbox, time given by the caller. plant_server's main wires it to LCM.
///
/// State machine (session s is Options::session when given, else adopted from the first START
/// on DLC_REPETITION):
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
/// Every START/END that is not new (the coordinator's heartbeat) is answered with PLANT_STATUS,
/// so a lost status is recovered. Messages of another session, an earlier repetition or step
/// (stale), a step already answered (duplicate) or a later one (out of range) change nothing and
/// are counted; so is an input whose u is not finite (it does not count as hearing the axis).
/// A peer silent for `peer_timeout` (no DLC_REPETITION at all, or no AXIS<i>_INPUT
/// while the plant waits for it) ends the endpoint with failure() naming the channel.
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
  };

  /// `plant` must outlive nothing: the endpoint owns it. `outbox` must outlive the endpoint.
  PlantEndpoint(std::unique_ptr<Plant> plant, Outbox& outbox, Options options, TimePoint now);

  void OnRepetition(const repetition_t& message, TimePoint now);
  /// An AXIS<axis>_INPUT message (the channel's axis, not a field of the message).
  void OnInput(int axis, const axis_input_t& message, TimePoint now);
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
  /// One line for the log at exit: counters.
  std::string Summary() const;

 private:
  void StartRepetition(int rep, TimePoint now);
  void PublishStep(TimePoint now);
  void SendStatus();
  void Fail(const std::string& why);
  // One line saying that `message`'s p or T is not this plant's, and the fix.
  std::string SamplingMismatch(const repetition_t& message) const;

  std::unique_ptr<Plant> plant_;
  Outbox& outbox_;
  Options options_;
  int num_axes_;

  int8_t state_ = plant_status_t::IDLE;
  int rep_ = 0;
  std::vector<axis_output_t> outputs_;  // this step's message per axis, for retransmission
  Eigen::VectorXd inputs_;              // u_i(k) received so far
  std::vector<bool> answered_;          // axis i answered step k
  TimePoint retransmit_at_;
  CoordinatorWatch coordinator_;        // the run's session; is the coordinator alive?
  std::vector<TimePoint> axis_heard_;   // last useful AXIS<i>_INPUT, or start of the wait

  bool stopped_ = false;
  std::string failure_;
  std::string unfit_start_;  // the last START of another p or T heard before the session
  IgnoredMessages ignored_;
  int64_t retransmissions_ = 0;
  int64_t restarts_ = 0;
  int restarts_this_rep_ = 0;       // of rep_
  std::vector<int> restarts_by_axis_;  // of rep_, by the axis that asked
  int most_restarts_in_a_rep_ = 0;  // the largest restarts_this_rep_ so far
};

}  // namespace dlc
