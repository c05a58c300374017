#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "dlc/learning/agent_store.h"
#include "dlc/learning/axis_learner.h"
#include "dlc/common/output_kind.h"
#include "dlc/common/protocol_mode.h"
#include "dlc/protocol/coordinator_watch.h"
#include "dlc/protocol/outboxes.h"
#include "dlc/protocol/protocol_counters.h"
#include "dlc/axis_history_t.hpp"
#include "dlc/axis_input_t.hpp"
#include "dlc/axis_output_t.hpp"
#include "dlc/axis_report_t.hpp"
#include "dlc/repetition_t.hpp"

namespace dlc {

/// One axis agent's side of the lock-step protocol, as a plain class (no LCM): decoded messages
/// in, messages out through an Outbox, time given by the caller. axis_agent's main wires it.
///
/// The agent accepts only Options::session when given; otherwise it adopts the session of the
/// first START or END it hears on DLC_REPETITION (the
/// coordinator repeats its current phase as a heartbeat, so a restarted agent learns it within
/// one heartbeat). With n = the learner's next repetition (completed + 1):
///
///   AXIS<i>_OUTPUT(j = n, k): record y(k), answer AXIS<i>_INPUT(n, k, u(k)); at k = p first
///        save y(0..p) (AgentStore outputs file), then answer with an ack. A duplicate output is
///        answered again with the same input; the first value recorded is kept (a duplicate of
///        another value is counted as conflicting). An output whose learned value (or position)
///        is not finite is counted as rejected and changes nothing, not even the plant's timer.
///   AXIS<i>_OUTPUT(n, k) while some y(0..k-1) is missing (the agent was restarted in the middle
///        of rep n): answer with restart = 1; the plant runs rep n again from step 0. The agent's
///        input for n is its saved memory's, so the re-run reproduces the same samples.
///   END(n) with y(0..p) recorded: FinishRepetition (learn once), save the report, then the
///        memory (atomically), publish AXIS<i>_REPORT(n); n becomes n+1.
///   END(n-1) (a repeated END, also after a restart): publish the saved report again.
///   AXIS<i>_OUTPUT(n-1, k): the plant runs the repetition this agent learned last again
///        (every process was killed after the agents learned it, before the coordinator's
///        journal held it, so the coordinator resumes at it): answered with the saved report's
///        u(k), at k = p with an ack, nothing recorded (the same y(k): duplicate; another:
///        conflicting); END(n-1) then gets the saved report, so the run resumes unchanged.
///   STOP: stopped().
///   ABORT: failure() (another process refused the run).
/// A START this agent cannot run (another p, T or mode; a repetition its memory cannot be at,
/// see CheckMemoryFitsTheRun) ends it with failure(), and it refuses the run to the plant and
/// the coordinator (dlc/protocol/refusal.h), which then end at once naming it.
/// Everything else (another session, j < n stale, j > n out of range, k outside 0..p) is
/// ignored and counted.
///
/// protocol.mode realtime: AXIS<i>_OUTPUT(n, k < p) is answered with u(k) at once, nothing
/// recorded, no restart (a missed sample is the plant's to hold). batch: START(n) is answered
/// with AXIS<i>_TABLE(n), u(0..p-1), at every repeated START until n's history is in. In both,
/// AXIS<i>_HISTORY(n) is what the agent learns from, at once (a played repetition is never run
/// again): y(0..p) and the inputs really applied (AxisLearner::RecordAppliedInput); the report
/// and the memory are saved, then the history is acknowledged with AXIS<i>_INPUT(n, p), and
/// END(n) is answered with the saved report. A repeated history of n is acknowledged again (the
/// same: duplicate; another: conflicting, what was learned stays). A plant killed after some
/// agents learned from its histories and restarted plays repetition n - 1 again: START(n - 1)
/// (batch) is then answered with the table of n - 1 and OUTPUT(n - 1, k) (realtime) with its
/// u(k), both the input the saved report says was applied, so the other agents get the same
/// history (batch), or one really applied (realtime).
///
/// Because the plant reports DONE(n) only after every agent acked step p (or its history),
/// and an ack is sent only after y(0..p) is on disk, every agent can learn from a repetition
/// the coordinator ends, even one restarted after its ack: no agent learns from a repetition
/// another agent has to run again, and the run's results equal an uninterrupted one's.
class AgentEndpoint {
 public:
  using TimePoint = ProtocolClock::time_point;
  using Duration = ProtocolClock::duration;

  using Outbox = AgentOutbox;

  struct Options {
    Duration peer_timeout = std::chrono::seconds(10);
    /// T [s] of the agent's configuration (> 0): a START of our session announcing another T
    /// (or another p than the learner's) ends the agent with a clear failure.
    double sample_time = 0.0;
    /// Non-zero: the run's session, given up front; no other session is ever adopted.
    int64_t session = 0;
    /// protocol.mode (a START of another ends the agent, like another p or T) and time_scale:
    /// a batch agent waits for its history up to peer_timeout plus the playing, p T time_scale.
    ProtocolSpec protocol;
  };

  /// Resumes from `store` (may be null: nothing is saved) when it holds a memory: the learner is
  /// restored, and a repetition's outputs saved before its ack are recorded again.
  /// Throws std::runtime_error/invalid_argument when the stored state doesn't fit the learner.
  AgentEndpoint(AxisLearner learner, OutputKind output, Outbox& outbox, const AgentStore* store,
                Options options, TimePoint now);

  void OnRepetition(const repetition_t& message, TimePoint now);
  void OnOutput(const axis_output_t& message, TimePoint now);
  /// AXIS<i>_HISTORY (realtime, batch).
  void OnHistory(const axis_history_t& message, TimePoint now);
  /// Call at (or after) next_deadline(): peer timeouts.
  void OnTimer(TimePoint now);
  TimePoint next_deadline() const;

  bool stopped() const { return stopped_; }
  /// Why this agent's learning diverged (NonFiniteIn, NonFiniteNextInput of its last
  /// repetition), or empty. A report with a number that is not finite is still sent: the
  /// coordinator stops the run on it; an input that is not finite ends the agent (failure())
  /// at the START of the repetition that would play it.
  const std::string& diverged() const { return diverged_; }
  const std::string& failure() const { return failure_; }
  bool finished() const { return stopped_ || !failure_.empty(); }

  const AxisLearner& learner() const { return learner_; }
  int64_t session() const { return coordinator_.session(); }
  const IgnoredMessages& ignored() const { return ignored_; }
  int64_t restart_requests() const { return restart_requests_; }
  std::string Summary() const;
  /// One line for the log at start, empty when there is nothing to say: the store's newest
  /// memory slot was damaged and the agent resumed from the older one (AgentStore::Learned::
  /// passed_over). A memory that then does not fit the run fails naming that slot.
  const std::string& resume_note() const { return resume_note_; }

 private:
  bool has_outputs_before(int k) const;
  // Fails when the coordinator keeps running a repetition this agent's memory cannot be at.
  void CheckMemoryFitsTheRun(int coordinator_rep, TimePoint now);
  // How long a START that does not fit the memory may go on before it is refused: longer than
  // any delayed or reordered copy, shorter than the peer timeout.
  static constexpr Duration kUnfitMemoryGrace = std::chrono::milliseconds(500);
  // Learns from the running repetition (once), saves report and memory: FinishRepetition also
  // sends the report (lock-step, at END); a history is learned from at once, reported at END.
  void FinishRepetition();
  void Learn();
  void SendReport();
  // `answers`: the nonce of the output or history this input replies to.
  void SendInput(int rep, int step, double u, bool restart, std::int64_t answers);
  // u(0..p-1) of repetition `rep`.
  void SendTable(int rep, const Eigen::VectorXd& u);
  // True when `rep` is the repetition this agent learned last, which a restarted plant plays
  // (realtime, batch) or a resumed coordinator runs (lock-step) again: it answers from that
  // report's (applied) input.
  bool Replays(int rep) const;
  // The record of repetition `rep`'s y(0..p) (and applied input) is on disk: acknowledge it.
  void SaveOutputsThenAck(int rep, std::int64_t answers);
  // How long the plant may be silent while rep n runs: batch adds the playing.
  Duration plant_timeout() const;
  void Fail(const std::string& why);
  // Fail, and tell the plant and the coordinator (dlc/protocol/refusal.h): this agent cannot take
  // part in the run it hears (at repetition `rep`). Precondition: the session is bound.
  void Refuse(const std::string& why, int rep);

  AxisLearner learner_;
  OutputKind output_;
  Outbox& outbox_;
  const AgentStore* store_;
  Options options_;
  int steps_;

  Eigen::VectorXd y_;            // y(k) of the running repetition, as recorded
  std::vector<bool> recorded_;
  std::vector<std::int8_t> held_;      // which samples the plant held (realtime), or empty
  int saved_outputs_rep_ = 0;    // the repetition whose y(0..p) is on disk
  std::optional<AxisRepetitionReport> last_report_;  // of repetition n-1

  CoordinatorWatch coordinator_;   // the run's session; is the coordinator alive?
  int coordinator_start_rep_ = 0;  // the repetition the coordinator last said was running
  std::optional<TimePoint> unfit_since_;  // first START since then that the memory cannot fit
  TimePoint plant_heard_;          // last useful output, or when rep n was started

  AgentStore::DamagedSlot damaged_slot_;  // passed over on load (path empty: none)
  std::string resume_note_;
  bool stopped_ = false;
  std::string diverged_;
  std::string failure_;
  IgnoredMessages ignored_;
  int64_t restart_requests_ = 0;
};

}  // namespace dlc
