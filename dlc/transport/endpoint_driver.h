#pragma once

#include <functional>
#include <string>
#include <utility>

#include "dlc/transport/bus.h"

namespace dlc {

/// Runs one protocol endpoint (PlantEndpoint, AgentEndpoint, RepetitionCoordinator: anything
/// with OnTimer(now), next_deadline() and finished()) on a Bus: message handlers get the bus's
/// current time, one bus timer is kept armed at the endpoint's next deadline, and the loop ends
/// when the endpoint has finished (or on SIGINT/SIGTERM for a process bus).
///
/// Precondition: the bus outlives the driver, and the driver outlives every Run() of the bus
/// (its subscriptions point here).
template <class Endpoint>
class EndpointDriver {
 public:
  /// Drives on `bus` (see the precondition above); Attach() the endpoint before Run().
  explicit EndpointDriver(Bus& bus) : bus_(bus) {}
  ~EndpointDriver() {
    if (armed_) bus_.Cancel(timer_);
  }
  EndpointDriver(const EndpointDriver&) = delete;
  EndpointDriver& operator=(const EndpointDriver&) = delete;

  /// The bus it drives on.
  Bus& bus() { return bus_; }

  /// The endpoint to drive; must be set before Run() and outlive it. Arms its timer.
  void Attach(Endpoint* endpoint) {
    endpoint_ = endpoint;
    Update();
  }

  /// Subscribes `channel`; each message is handed to `handle(endpoint, message, now)`.
  template <class Msg, class Handle>
  void Subscribe(const std::string& channel, Handle handle) {
    bus_.Subscribe<Msg>(channel, [this, handle](const Msg& message) {
      if (endpoint_ == nullptr || endpoint_->finished()) return;
      handle(*endpoint_, message, bus_.Now());
      Update();
    });
  }

  /// Runs until the endpoint finished; returns true when a signal ended it first.
  bool Run() {
    Update();
    if (endpoint_->finished()) return false;
    return bus_.Run();
  }

 private:
  void Update() {
    if (endpoint_->finished()) {
      bus_.Stop();
      return;
    }
    const Bus::TimePoint deadline = endpoint_->next_deadline();
    if (armed_ && deadline == armed_at_) return;
    if (armed_) bus_.Cancel(timer_);
    armed_ = true;
    armed_at_ = deadline;
    timer_ = bus_.ScheduleAt(deadline, [this] {
      armed_ = false;
      endpoint_->OnTimer(bus_.Now());
      Update();
    });
  }

  Bus& bus_;
  Endpoint* endpoint_ = nullptr;
  Bus::TimerId timer_ = 0;
  bool armed_ = false;
  Bus::TimePoint armed_at_{};
};

}  // namespace dlc
