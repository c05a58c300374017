#pragma once

#include <cstdint>
#include <string>

#include "dlc/common/protocol_mode.h"
#include "dlc/protocol/coordinator_watch.h"
#include "dlc/protocol/protocol_counters.h"
#include "dlc/repetition_t.hpp"

namespace dlc {

// Admission: the checks every endpoint makes before a message may change anything, in one
// place. A message is admitted when it is of the run's session (the coordinator's, adopted or
// pinned by CoordinatorWatch), of the repetition the receiver is at, and, for a START, of a run
// of this process's p, T and protocol.mode. A message that is not admitted changes nothing
// and is counted in IgnoredMessages under the reason: foreign_session, stale (an earlier
// repetition) or out_of_range (a later one). A START of another p, T or mode is not counted:
// it is a wrong setup, which the endpoint refuses with RunMismatch's line.

/// What every process of one run must agree on: p, T and protocol.mode (one dlc split).
struct RunShape {
  int steps = 0;             ///< p: samples per repetition
  double sample_time = 0.0;  ///< T in seconds
  ProtocolMode mode = ProtocolMode::kLockstep;  ///< protocol.mode
};

/// True when START `message` is of a run of shape `ours`: the same p, the same mode and the
/// same T, exactly (every process reads T from the same file, so a T one ulp off is another
/// file: no tolerance).
bool FitsRun(const repetition_t& message, const RunShape& ours);

/// The one line refusing a START that does not fit: the coordinator's p, T and mode, then
/// ours, then the fix. `we` names this side: "this plant", "this agent's configuration".
std::string RunMismatch(const repetition_t& message, const RunShape& ours, const std::string& we);

/// The session check of a DLC_REPETITION message: CoordinatorWatch::Admit (which may open the
/// session when `may_open`); false, counted as foreign_session, when it is not admitted.
bool AdmitRepetition(CoordinatorWatch& watch, const repetition_t& message, bool may_open,
                     ProtocolClock::time_point now, IgnoredMessages& ignored);

/// The session check of any other message of a plant or an agent (an input, output, history
/// or table): true when `session` is the one `watch` follows; false, counted as
/// foreign_session, otherwise (also before any session is bound).
bool AdmitSession(const CoordinatorWatch& watch, int64_t session, IgnoredMessages& ignored);

/// The same for the coordinator, whose session is its own `run_session`.
bool AdmitSession(int64_t run_session, int64_t session, IgnoredMessages& ignored);

/// The repetition check of a message that must be of repetition `current`: true for it; false,
/// counted as stale (an earlier one) or out_of_range (a later one), otherwise.
bool AdmitRep(int rep, int current, IgnoredMessages& ignored);

/// Counts a message of repetition `rep` that came when repetition `last` no longer takes any:
/// stale up to `last` (a late copy), out_of_range after it (a repetition not started).
void CountAfterEnd(int rep, int last, IgnoredMessages& ignored);

}  // namespace dlc
