#include "dlc/protocol/admission.h"

#include "dlc/common/text_format.h"
#include "dlc/protocol/protocol_mode_wire.h"

namespace dlc {
namespace {

// The one place a message of another session is counted.
bool CountUnlessOurs(bool ours, IgnoredMessages& ignored) {
  if (!ours) ++ignored.foreign_session;
  return ours;
}

}  // namespace

bool FitsRun(const repetition_t& message, const RunShape& ours) {
  return message.steps == ours.steps && message.sample_time == ours.sample_time &&
         message.mode == WireMode(ours.mode);
}

std::string RunMismatch(const repetition_t& message, const RunShape& ours, const std::string& we) {
  return "the coordinator runs p = " + std::to_string(message.steps) + " samples of T = " +
         FormatShortest(message.sample_time) + " s in " + WireModeName(message.mode) +
         " mode, " + we + " p = " + std::to_string(ours.steps) + " of T = " +
         FormatShortest(ours.sample_time) + " s in " + ToString(ours.mode) +
         " mode: give every process the files of one dlc split (or the same scenario and --set "
         "options)";
}

bool AdmitRepetition(CoordinatorWatch& watch, const repetition_t& message, bool may_open,
                     ProtocolClock::time_point now, IgnoredMessages& ignored) {
  return CountUnlessOurs(watch.Admit(message.session, message.auth.instance, may_open, now),
                         ignored);
}

bool AdmitSession(const CoordinatorWatch& watch, int64_t session, IgnoredMessages& ignored) {
  return CountUnlessOurs(watch.IsOurs(session), ignored);
}

bool AdmitSession(int64_t run_session, int64_t session, IgnoredMessages& ignored) {
  return CountUnlessOurs(session == run_session, ignored);
}

bool AdmitRep(int rep, int current, IgnoredMessages& ignored) {
  if (rep < current) {
    ++ignored.stale;
  } else if (rep > current) {
    ++ignored.out_of_range;
  }
  return rep == current;
}

void CountAfterEnd(int rep, int last, IgnoredMessages& ignored) {
  ++(rep <= last ? ignored.stale : ignored.out_of_range);
}

}  // namespace dlc
