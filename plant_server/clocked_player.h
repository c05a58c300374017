#pragma once

#include "dlc/protocol/protocol_counters.h"

namespace dlc {

/// The plant's clocked player (realtime; batch with time_scale > 0): a repetition started at
/// t0 has its step k due at t0 + k P, absolute, so that a late step does not delay the next
/// ones. The player says when the next step is due and how late each was taken; what is
/// applied is the tape's (RepetitionTape::Apply: what arrived in time, the rest held).
class ClockedPlayer {
 public:
  using TimePoint = ProtocolClock::time_point;
  using Duration = ProtocolClock::duration;

  /// Precondition: period > 0 (P = T * time_scale).
  explicit ClockedPlayer(Duration period) : period_(period) {}

  Duration period() const { return period_; }
  /// Step 0 is due at `t0`.
  void Start(TimePoint t0) { due_ = t0; }
  /// When the next step is due.
  TimePoint deadline() const { return due_; }
  bool IsDue(TimePoint now) const { return now >= due_; }
  /// The step due is taken at `now` (precondition: IsDue(now)): returns how late, and the next
  /// step is due one period after this one was.
  Duration Take(TimePoint now) {
    const Duration late = now - due_;
    due_ += period_;
    return late;
  }

 private:
  Duration period_;
  TimePoint due_{};
};

}  // namespace dlc
