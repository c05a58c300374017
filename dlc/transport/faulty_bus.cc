#include "dlc/transport/faulty_bus.h"

#include <memory>
#include <vector>

namespace dlc {

FaultyBus::FaultyBus(Bus& inner, const FaultPlan& plan)
    : WrappingBus(inner), plan_(plan), rng_(plan.seed) {}

FaultyBus::~FaultyBus() {
  for (TimerId id : pending_) inner().Cancel(id);
}

void FaultyBus::DoSubscribe(const std::string& channel, RawHandler handler) {
  inner().SubscribeRaw(channel, [this, handler = std::move(handler)](const std::uint8_t* data,
                                                                    std::size_t size) {
    Receive(handler, data, size);
  });
}

void FaultyBus::Receive(const RawHandler& handler, const std::uint8_t* data, std::size_t size) {
  if (!plan_.active()) {
    handler(data, size);
    return;
  }
  int copies = 1;
  if (plan_.duplicate > 0 && Draw() < plan_.duplicate) {
    copies = 2;
    ++injected_.duplicated;
  }
  for (int copy = 0; copy < copies; ++copy) {
    if (plan_.drop > 0 && Draw() < plan_.drop) {
      ++injected_.dropped;
    } else if (plan_.delay > 0 && Draw() < plan_.delay) {
      ++injected_.delayed;
      DeliverLater(handler, data, size);
    } else {
      handler(data, size);
    }
  }
}

void FaultyBus::DeliverLater(const RawHandler& handler, const std::uint8_t* data,
                             std::size_t size) {
  // Uniform in (0, max_delay]: never zero, so a delayed copy really waits for the loop.
  const auto max_us = static_cast<double>(plan_.max_delay.count());
  const auto delay = std::chrono::microseconds(
      1 + static_cast<long long>((1.0 - Draw()) * (max_us - 1.0)));
  auto bytes = std::make_shared<std::vector<std::uint8_t>>(data, data + size);
  auto id = std::make_shared<TimerId>(0);
  *id = inner().ScheduleAt(inner().Now() + delay, [this, handler, bytes, id] {
    pending_.erase(*id);
    handler(bytes->data(), bytes->size());  // a handler's exception leaves Run()
  });
  pending_.insert(*id);
}

}  // namespace dlc
