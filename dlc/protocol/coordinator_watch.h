#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <utility>

#include "dlc/protocol/protocol_counters.h"

namespace dlc {

/// What a plant or an agent endpoint knows of the coordinator: the run's session, adopted from
/// the first acceptable message on DLC_REPETITION, and when it last heard from it. The
/// coordinator repeats its current phase as a heartbeat, so silence for `timeout` means it is
/// gone (or, before any message, that it never started).
class CoordinatorWatch {
 public:
  using TimePoint = ProtocolClock::time_point;  ///< a moment on the protocol's clock
  using Duration = ProtocolClock::duration;     ///< a span on the protocol's clock

  /// `channel` is the repetition channel, named in failure messages; silence for `timeout` from
  /// `now` on means the coordinator is gone.
  CoordinatorWatch(std::string channel, Duration timeout, TimePoint now)
      : channel_(std::move(channel)), timeout_(timeout), heard_(now) {}

  /// True once a session is adopted (Bind, or Admit of the opening message).
  bool bound() const { return bound_; }
  /// True when the run's session was given up front (Pin).
  bool pinned() const { return pinned_ != 0; }
  /// The adopted session; 0 before bound().
  int64_t session() const { return session_; }
  /// Adopts the run's session. Precondition: !bound().
  void Bind(int64_t session) {
    bound_ = true;
    session_ = session;
  }
  /// True for a message of the adopted session.
  bool IsOurs(int64_t session) const { return bound_ && session == session_; }
  /// The coordinator spoke (in our session) at `now`.
  void Heard(TimePoint now) { heard_ = now; }
  /// Accepts only `session`, the run's id given to every process up front (dlc launch does):
  /// then no other session can open the run, not even one heard first.
  void Pin(int64_t session) { pinned_ = session; }

  /// The check every DLC_REPETITION message passes first: true, and Heard(now), for a message of
  /// our session from the coordinator we follow, or for the first message when `may_open` or
  /// when it is of the pinned session (it opens the session: Bind; a pinned session's ABORT
  /// heard before its first START is still the run's); false (another session's, or one that
  /// may not open it) otherwise. `writer` is the message's auth_t.instance (0 without keys). A message of our
  /// session from another writer is a coordinator restarted (its new instance) once the one we
  /// followed has been silent for kWriterSilence, and is followed from then on; before that it
  /// is a second coordinator given the same key and --session, and is refused, so that it
  /// cannot steer the run (CoordinatorCensus names it).
  bool Admit(int64_t session, int64_t writer, bool may_open, TimePoint now) {
    if (!bound_) {
      if (pinned_ != 0 ? session != pinned_ : !may_open) return false;
      Bind(session);
    } else if (!IsOurs(session)) {
      return false;
    } else if (writer != writer_ && now - writer_heard_ < kWriterSilence) {
      return false;
    }
    writer_ = writer;
    writer_heard_ = now;
    Heard(now);
    return true;
  }
  /// How long the coordinator we follow must be silent before another writer of our session is
  /// taken for its restart: many of its heartbeats (50 ms), far less than any restart takes.
  static constexpr Duration kWriterSilence = std::chrono::seconds(1);

  /// When Silence() may first become non-empty.
  TimePoint deadline() const { return heard_ + timeout_; }
  /// Why the coordinator counts as gone at `now` (one line naming the channel), or "".
  std::string Silence(TimePoint now) const;

 private:
  std::string channel_;
  Duration timeout_;
  TimePoint heard_;  // last message of our session, or construction before any
  bool bound_ = false;
  int64_t session_ = 0;
  int64_t pinned_ = 0;  // 0: adopt the first session that may open the run
  int64_t writer_ = 0;  // the instance of the coordinator we follow
  TimePoint writer_heard_{};
};

}  // namespace dlc
