#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "dlc/transport/bus.h"

namespace dlc {

/// The one-shot timers of a bus, in the order they are due, as a plain class: the bus asks it
/// when the earliest is due and which callbacks are due now, and waits on its own clock in
/// between. LcmBus keeps a single Asio timer armed at earliest() instead of one kernel timer per
/// ScheduleAt: the protocol's endpoints move their deadline at every message (a retransmission
/// interval from now), and re-arming the kernel's timer each time cost a syscall per message.
///
/// Timers due at the same moment run in the order they were scheduled.
class TimerQueue {
 public:
  using TimePoint = Bus::TimePoint;  ///< a moment on the bus's clock
  using TimerId = Bus::TimerId;  ///< names a timer, as the bus's ScheduleAt() does

  /// Adds a timer; returns its id (never 0, never reused).
  TimerId Schedule(TimePoint when, std::function<void()> callback);
  /// Forgets a timer that has not been taken yet; an unknown or taken id is ignored.
  void Cancel(TimerId id);
  /// When the earliest pending timer is due; nullopt when none is pending.
  std::optional<TimePoint> earliest() const;
  /// The timers due at `now` (when <= now), earliest first. The bus runs them one by one with
  /// Take(), so that one cancelled by an earlier one's callback does not run, and one scheduled
  /// by a callback, even if already due, waits for the next round (a callback that schedules
  /// itself again cannot starve the loop).
  std::vector<TimerId> DueAt(TimePoint now) const;
  /// Removes a pending timer and returns its callback; nullopt for an unknown, cancelled or
  /// taken id.
  std::optional<std::function<void()>> Take(TimerId id);
  /// Pending timers.
  std::size_t size() const { return by_id_.size(); }

 private:
  using Key = std::pair<TimePoint, TimerId>;  // ids grow: ties run in scheduling order
  std::map<Key, std::function<void()>> due_order_;
  std::map<TimerId, TimePoint> by_id_;
  TimerId next_id_ = 1;
};

}  // namespace dlc
