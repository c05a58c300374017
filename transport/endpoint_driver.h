#pragma once

#include <functional>
#include <utility>

#include "core/protocol_counters.h"
#include "transport/lcm_node.h"

namespace dlc {

/// Runs one protocol endpoint (PlantEndpoint, AgentEndpoint, RepetitionCoordinator: anything
/// with OnTimer(now), next_deadline() and finished()) on an LcmNode: message handlers get the
/// current time, one Asio timer is kept armed at the endpoint's next deadline, and the loop ends
/// when the endpoint has finished (or on SIGINT/SIGTERM).
template <class Endpoint>
class EndpointDriver {
 public:
  explicit EndpointDriver(LcmNode& node) : node_(node), timer_(node.io()) {}

  /// The endpoint to drive; must be set before Run() and outlive it.
  void Attach(Endpoint* endpoint) { endpoint_ = endpoint; }

  /// Subscribes `channel`; each message is handed to `handle(endpoint, message, now)`.
  template <class Msg, class Handle>
  void Subscribe(const std::string& channel, Handle handle) {
    node_.Subscribe<Msg>(channel, [this, handle](const Msg& message) {
      if (endpoint_ == nullptr || endpoint_->finished()) return;
      handle(*endpoint_, message, ProtocolClock::now());
      Update();
    });
  }

  /// Runs until the endpoint finished; returns true when a signal ended it first.
  bool Run() {
    Update();
    if (endpoint_->finished()) return false;
    return node_.Run();
  }

 private:
  void Update() {
    if (endpoint_->finished()) {
      node_.Stop();
      return;
    }
    const ProtocolClock::time_point deadline = endpoint_->next_deadline();
    if (armed_ && deadline == armed_at_) return;
    armed_ = true;
    armed_at_ = deadline;
    timer_.expires_at(deadline);  // cancels the previous wait
    timer_.async_wait([this](const boost::system::error_code& error) {
      if (error) return;  // re-armed or cancelled
      armed_ = false;
      endpoint_->OnTimer(ProtocolClock::now());
      Update();
    });
  }

  LcmNode& node_;
  Endpoint* endpoint_ = nullptr;
  boost::asio::steady_timer timer_;
  bool armed_ = false;
  ProtocolClock::time_point armed_at_{};
};

}  // namespace dlc
