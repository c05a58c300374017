#pragma once

#include <functional>
#include <string>
#include <utility>

#include "dlc/transport/bus.h"

namespace dlc {

/// A bus that changes what passes through another one (faults, authentication) and takes
/// everything else from it: the clock, the timers, the loop and the URL. Subclasses implement
/// DoPublish and DoSubscribe, usually by calling inner().PublishRaw / SubscribeRaw.
///
/// Precondition: `inner` outlives this bus, and this bus outlives every Run() of `inner` (its
/// subscriptions on `inner` point here).
class WrappingBus : public Bus {
 public:
  TimePoint Now() const override { return inner_.Now(); }
  TimerId ScheduleAt(TimePoint when, std::function<void()> callback) override {
    return inner_.ScheduleAt(when, std::move(callback));
  }
  void Cancel(TimerId id) override { inner_.Cancel(id); }
  bool Run() override { return inner_.Run(); }
  void Stop() override { inner_.Stop(); }
  std::string url() const override { return inner_.url(); }
  InjectedFaults injected_faults() const override { return inner_.injected_faults(); }
  const AuthRejections* auth_rejections() const override { return inner_.auth_rejections(); }

 protected:
  /// Wraps `inner` (see the precondition above).
  explicit WrappingBus(Bus& inner) : inner_(inner) {}
  /// The wrapped bus.
  Bus& inner() { return inner_; }

 private:
  Bus& inner_;
};

}  // namespace dlc
