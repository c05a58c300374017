#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "axis_agent/agent_core.h"
#include "axis_agent/agent_mode.h"
#include "dlc/learning/agent_store.h"
#include "dlc/learning/axis_learner.h"
#include "dlc/common/output_kind.h"
#include "dlc/common/protocol_mode.h"
#include "dlc/protocol/admission.h"
#include "dlc/protocol/coordinator_watch.h"
#include "dlc/protocol/outboxes.h"
#include "dlc/protocol/protocol_counters.h"
#include "dlc/axis_history_t.hpp"
#include "dlc/axis_output_t.hpp"
#include "dlc/repetition_t.hpp"

namespace dlc {

/// One axis agent's side of the protocol, as a plain class (no LCM): decoded messages in,
/// messages out through an Outbox, time given by the caller. axis_agent's main wires it.
///
/// A state machine: one Stage, changed only by TransitionOn along After (the table of its
/// transitions), and a mode object (AgentMode: LockstepAgentMode, RealtimeAgentMode,
/// BatchAgentMode) for what differs between the protocol modes. Both are drawn in
/// docs/architecture.md#the-agents-state-machine.
/// The endpoint admits every message: another session is ignored (the agent accepts only
/// Options::session when given; otherwise it adopts the session of the first START or END it
/// hears of a run of its p, T and mode, which the coordinator repeats as a heartbeat; one of
/// another run's shape opens nothing and is counted out of range), so are j < n (stale, unless the mode
/// answers the repetition learned last again), j > n and k outside 0..p (out of range), and an
/// output whose learned value (or position) is not finite (rejected: not even a sign of the
/// plant). All are counted. A START of the run's session this agent cannot run (another p, T or
/// mode; a repetition its memory cannot be at, see CheckMemoryFitsTheRun) ends it with failure(), and it refuses
/// the run to the plant and the coordinator (dlc/protocol/refusal.h), which then end at once
/// naming it. So does a memory written in another session than the run's (another run's,
/// whatever it learned): refused when the session is adopted, or at construction when it was
/// given up front (Options::session). Refused at construction, before any coordinator was
/// heard, the agent is kRefusing, not yet finished: a coordinator started after it would
/// never hear that refusal, so it answers the first message of the run's coordinator with its
/// refusal again and only then fails (or at its peer timeout with no coordinator), with the
/// same failure() either way. STOP ends it with stopped(), ABORT (another process refused the
/// run) with failure().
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
    /// Takes the lines the learner has to say when it says them (AgentCore's `note`); may be
    /// empty.
    std::function<void(const std::string&)> note;
  };

  /// Where the agent is in the run, with n = the learner's next repetition (completed + 1).
  enum class Stage {
    kAwaitingSession,  ///< no START or END of the run heard yet
    kAwaitingStart,    ///< the coordinator does not run n (before START(n), after an END)
    kRunning,          ///< the coordinator runs n: the plant is due within the mode's timeout
    kRefusing,         ///< the run refused before its coordinator was heard (failure() says
                       ///< why): the refusal is sent again to its first message
    kStopped,          ///< STOP heard (stopped())
    kFailed,           ///< failure(): a refusal, ABORT, a silent peer, a diverged learning
  };
  /// What moves the stage.
  enum class Event {
    kCoordinatorHeard,  ///< a message of the coordinator we follow (the session is known)
    kStartOfNext,       ///< START(n)
    kStartOfOther,      ///< START(j), j != n
    kEnd,               ///< END(j), any j
    kLearned,           ///< n learned from a history (n is now n + 1)
    kStop,              ///< STOP
    kRefusal,           ///< the run refused (failure() set, the refusal sent to the peers)
    kFailure,           ///< failure() set
  };
  /// The stage after `event` in `stage`: the one table of the agent's transitions. An event
  /// that does not move the stage (and any in kStopped, kFailed) gives `stage` back.
  static Stage After(Stage stage, Event event);

  /// Resumes from `store` (may be null: nothing is saved) when it holds a memory: the learner is
  /// restored, and (lock-step) a repetition's outputs saved before its ack are recorded again.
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

  Stage stage() const { return stage_; }
  bool stopped() const { return stage_ == Stage::kStopped; }
  /// Why this agent's learning diverged (NonFiniteIn, NonFiniteNextInput of its last
  /// repetition), or empty. A report with a number that is not finite is still sent: the
  /// coordinator stops the run on it; an input that is not finite ends the agent (failure())
  /// at the START of the repetition that would play it.
  const std::string& diverged() const { return core_.diverged(); }
  const std::string& failure() const { return failure_; }
  bool finished() const { return stage_ == Stage::kStopped || stage_ == Stage::kFailed; }

  const AxisLearner& learner() const { return core_.learner(); }
  int64_t session() const { return coordinator_.session(); }
  const IgnoredMessages& ignored() const { return core_.ignored(); }
  int64_t restart_requests() const { return core_.restart_requests(); }
  /// The end-of-run line: session, repetitions learned, what was ignored, restart requests,
  /// and then an identifying learner's IdentificationSummary().
  std::string Summary() const;
  /// Empty unless the learner identifies its C_iB_i; else its IdentificationLine(), or how far
  /// the identification has come.
  std::string IdentificationSummary() const;
  /// One line for the log at start, empty when there is nothing to say: the store's newest
  /// memory slot was damaged and the agent resumed from the older one (AgentStore::Learned::
  /// passed_over). A memory that then does not fit the run fails naming that slot.
  const std::string& resume_note() const { return resume_note_; }
  /// One line for the log while kRefusing (empty otherwise): the refusal, and that the agent
  /// waits for the run's coordinator to hear it.
  std::string RefusingNote() const;

 private:
  // p, T and protocol.mode of this agent's configuration.
  RunShape Shape() const;
  void OnStart(const repetition_t& message, TimePoint now);
  void OnEnd(int rep, TimePoint now);
  // Every change of stage: to After(stage(), event); entering kRunning starts the plant's timer.
  void TransitionOn(Event event, TimePoint now);
  // Fails when the coordinator keeps running a repetition this agent's memory cannot be at.
  void CheckMemoryFitsTheRun(int coordinator_rep, TimePoint now);
  // Refuses the run (at repetition `rep`) when what was restored from the memory folder was
  // written in another session than the run's: another run's memory, however much it learned
  // (docs/protocol.md §7.5). True when it refused.
  bool RefuseAnotherRunsMemory(int rep, TimePoint now);
  // The run's session: the adopted one, else the one given up front (0: neither yet).
  int64_t RunSession() const;
  // How long a START that does not fit the memory may go on before it is refused: longer than
  // any delayed or reordered copy, shorter than the peer timeout.
  static constexpr Duration kUnfitMemoryGrace = std::chrono::milliseconds(500);
  void Fail(const std::string& why, TimePoint now);
  // failure() = `why`, named; then TransitionOn(event): kFailure, or kRefusal (Refuse).
  void FailOn(const std::string& why, Event event, TimePoint now);
  // Fail (kRefusing, when no coordinator was heard yet), and tell the plant and the coordinator
  // (dlc/protocol/refusal.h): this agent cannot take part in the run it hears (at repetition
  // `rep`); `memory_session`: RefusalReport's.
  // Precondition: RunSession() != 0.
  void Refuse(const std::string& why, int rep, TimePoint now, int64_t memory_session = 0);
  // kRefusing: the coordinator's first admitted message is answered with the refusal again.
  void OnRepetitionWhileRefusing(const repetition_t& message, TimePoint now);
  // True while the agent takes part in the run: neither refusing nor finished.
  bool TakesPart() const { return stage_ != Stage::kRefusing && !finished(); }

  Options options_;
  CoordinatorWatch coordinator_;  // the run's session; is the coordinator alive?
  AgentCore core_;
  std::unique_ptr<AgentMode> mode_;
  Stage stage_ = Stage::kAwaitingSession;
  TimePoint plant_heard_;  // last useful output or history, or when kRunning was entered
  std::optional<TimePoint> unfit_since_;  // first START since then that the memory cannot fit
  std::string unfit_start_;  // the last START of another run's shape heard before any session

  AgentStore::DamagedSlot damaged_slot_;  // passed over on load (path empty: none)
  std::string resume_note_;
  std::string failure_;
  // What Refuse() sent (SendRefusal's rep and memory_session), sent again from kRefusing.
  struct Refusal {
    int rep = 0;
    int64_t memory_session = 0;
  };
  Refusal refusal_;
};

}  // namespace dlc
