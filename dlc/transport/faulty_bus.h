#pragma once

#include <random>
#include <set>
#include <string>

#include "dlc/transport/bus.h"
#include "dlc/transport/fault_plan.h"
#include "dlc/transport/wrapping_bus.h"

namespace dlc {

/// A bus that injects a FaultPlan's receive faults (loss, duplication, delay and so
/// reordering) into every message it hands its subscribers, before decoding; publishing, the
/// clock, timers and the loop are the wrapped bus's. Delayed copies wait on the wrapped bus's
/// timers. Decisions come from a generator seeded with the plan's seed, so a plan replays the
/// same decisions for the same sequence of messages.
///
/// Precondition: as WrappingBus's.
class FaultyBus final : public WrappingBus {
 public:
  /// Injects `plan`'s faults into every message `inner` delivers to this bus's subscribers.
  FaultyBus(Bus& inner, const FaultPlan& plan);
  ~FaultyBus() override;

  InjectedFaults injected_faults() const override { return injected_; }

  /// The faults this bus injects.
  const FaultPlan& plan() const { return plan_; }

 private:
  bool DoPublish(const std::string& channel, const void* data, std::size_t size) override {
    return inner().PublishRaw(channel, data, size);
  }
  void DoSubscribe(const std::string& channel, RawHandler handler) override;
  // Delivers now, later, twice or never, as the plan draws.
  void Receive(const RawHandler& handler, const std::uint8_t* data, std::size_t size);
  void DeliverLater(const RawHandler& handler, const std::uint8_t* data, std::size_t size);
  double Draw() { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_); }

  FaultPlan plan_;
  std::mt19937_64 rng_;
  std::set<TimerId> pending_;  // delayed copies not delivered yet
  InjectedFaults injected_;
};

}  // namespace dlc
