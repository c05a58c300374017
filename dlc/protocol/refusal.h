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
/// repetitions.
axis_report_t RefusalReport(int64_t session, int axis, int learned);
/// True for RefusalReport's form: no samples, no inputs.
bool IsRefusal(const axis_report_t& message);

/// The coordinator's line for agent `axis`'s refusal (RefusalReport) heard while it runs
/// repetition `rep`: why, from how much the agent's memory has learned, and the fix.
std::string DescribeAgentRefusal(int axis, int learned, int rep);
/// The line of a process that heard the coordinator's ABORT of repetition `rep`.
std::string DescribeAbort(int rep);

}  // namespace dlc
