#include "coordinator/replay_bus.h"

#include <algorithm>
#include <utility>

#include "dlc/protocol/channels.h"
#include "dlc/repetition_t.hpp"
#include "dlc/transport/lcm_wire_bounds.h"

namespace dlc {

namespace {

// The rejections counted in `now` and not in `before`, reason by reason.
AuthRejections Since(const AuthRejections& before, const AuthRejections& now) {
  AuthRejections d;
  d.malformed = now.malformed - before.malformed;
  d.unsigned_messages = now.unsigned_messages - before.unsigned_messages;
  d.foreign_key_set = now.foreign_key_set - before.foreign_key_set;
  d.wrong_writer = now.wrong_writer - before.wrong_writer;
  d.bad_tag = now.bad_tag - before.bad_tag;
  d.replayed = now.replayed - before.replayed;
  d.outside_window = now.outside_window - before.outside_window;
  return d;
}

// The reason alone: "bad tag", not "1 bad tag" (one event is one message).
std::string Reason(const AuthRejections& one) {
  const std::string text = one.ToString();
  const std::size_t space = text.find(' ');
  return space == std::string::npos ? text : text.substr(space + 1);
}

}  // namespace

ReplayBus::ReplayBus(const std::string& log_path, std::optional<AuthPolicy> policy,
                     std::ostream& say)
    : log_(log_path), say_(say) {
  outer_ = &log_;
  if (policy) {
    // Judged by the recorded moment: a message within the window of when it was recorded is
    // fresh, however old the log.
    auth_ = std::make_unique<AuthenticatingBus>(log_, std::move(*policy),
                                                [this] { return log_.WallClockNanos(); });
    outer_ = auth_.get();
  }
  // The coordinator reads no DLC_REPETITION, but the log's are the recorded coordinator's, and
  // what the sessions are named by (SessionsInLog): checked, and named when refused, as well.
  outer_->SubscribeRaw(RepetitionChannel(), [](const std::uint8_t*, std::size_t) {});
  log_.SetAfterEachEvent([this](const LogEventPlace& place) { NameRefusal(place); });
}

void ReplayBus::NameRefusal(const LogEventPlace& place) {
  std::string why;
  if (const AuthRejections* rejections = outer_->auth_rejections()) {
    const AuthRejections added = Since(seen_, *rejections);
    if (added.total() > 0) why = Reason(added);
    seen_ = *rejections;
  }
  if (outer_->decode_failures() > undecodable_) {
    why = "does not decode as its channel's type";
    undecodable_ = outer_->decode_failures();
  }
  if (why.empty() && endpoint_refusal_) why = endpoint_refusal_();
  if (why.empty()) return;
  ++refused_;
  say_ << log_.path() << ": " << place.ToString() << " on " << place.channel << ": refused ("
       << why << "), left out" << std::endl;
}

std::vector<LoggedSession> SessionsInLog(const std::string& log_path,
                                         const std::optional<AuthPolicy>& policy) {
  std::vector<LoggedSession> sessions;
  LcmLogBus log(log_path);
  std::unique_ptr<AuthenticatingBus> auth;
  Bus* bus = &log;
  if (policy) {
    auth = std::make_unique<AuthenticatingBus>(log, *policy, [&log] { return log.WallClockNanos(); });
    bus = auth.get();
  }
  bus->Subscribe<repetition_t>(RepetitionChannel(), [&sessions](const repetition_t& m) {
    auto it = std::find_if(sessions.begin(), sessions.end(),
                           [&m](const LoggedSession& s) { return s.session == m.session; });
    if (it == sessions.end()) {
      sessions.push_back({m.session, 0, m.steps, m.sample_time, m.mode});
      it = sessions.end() - 1;
    }
    if (m.phase == repetition_t::END) it->repetitions = std::max(it->repetitions, m.rep);
  });
  log.Run();
  return sessions;
}

std::string DescribeSessions(const std::vector<LoggedSession>& sessions) {
  std::string text;
  for (const LoggedSession& s : sessions) {
    if (!text.empty()) text += ", ";
    text += "session " + std::to_string(s.session) + " (" + std::to_string(s.repetitions) +
            (s.repetitions == 1 ? " repetition)" : " repetitions)");
  }
  return text;
}

}  // namespace dlc
