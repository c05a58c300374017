#pragma once

#include <string>

#include "dlc/axis_input_t.hpp"
#include "dlc/axis_report_t.hpp"
#include "dlc/plant_status_t.hpp"

namespace dlc {

// A refusal: a process that cannot take part in the run it hears (an agent whose --memory
// folder is another run's or lost, a plant or an agent whose file is of another split) says so
// before it quits, so that its peers end at once naming it instead of blaming each other after
// their timeouts. An agent tells the plant (axis_input_t, restart = REFUSE) and the coordinator
// (axis_report_t without samples); the plant tells the coordinator (plant_status_t REFUSED);
// the coordinator then ends the run for everyone (repetition_t ABORT). Only the session is
// checked: with --keys, only the channel's writer can sign one. Every refusal is sent
// kRefusalCopies times at once (a lost one leaves the peers their timeouts, as before).

/// How many copies of a refusal are sent at once.
inline constexpr int kRefusalCopies = 3;

/// Agent -> plant: the refusal of `session` (no output answered).
axis_input_t RefusalInput(int64_t session, int rep);
/// Agent `axis` -> coordinator: the refusal of an agent whose memory has learned `learned`
/// repetitions; `memory_session`: the session of another run that memory was written in (the
/// reason, then), or 0. It travels in the fields a refusal has no use for, losslessly: its high
/// and low 32 bits as max_abs_error and rms_error (0 and 0 for none: a session is never 0).
axis_report_t RefusalReport(int64_t session, int axis, int learned, int64_t memory_session = 0);
/// True for RefusalReport's form: no samples, no inputs.
bool IsRefusal(const axis_report_t& message);
/// RefusalReport's `memory_session` of `refusal` (0: none, or a number that is not one).
/// Precondition: IsRefusal(refusal).
int64_t RefusedMemorySession(const axis_report_t& refusal);

/// The coordinator's line for agent `axis`'s refusal (RefusalReport) heard while it runs
/// repetition `rep` of session `run_session`: why, from the session the agent's memory was
/// written in when it is another run's (`memory_session`, 0 when not), else from how much it
/// has learned, and the fix.
std::string DescribeAgentRefusal(int axis, int learned, int rep, int64_t memory_session = 0,
                                 int64_t run_session = 0);
/// The line of a process that heard the coordinator's ABORT of repetition `rep`.
std::string DescribeAbort(int rep);

}  // namespace dlc
