#include "dlc/transport/in_memory_bus.h"

#include <memory>
#include <stdexcept>

namespace dlc {

InMemoryNetwork::InMemoryNetwork(Options options) : options_(options), rng_(options.seed) {
  const auto probability = [](double p) { return p >= 0.0 && p <= 1.0; };
  if (!probability(options_.drop) || !probability(options_.duplicate)) {
    throw std::invalid_argument("in-memory network: drop and duplicate must be in [0, 1]");
  }
  if (options_.min_latency.count() < 0 || options_.max_latency < options_.min_latency) {
    throw std::invalid_argument(
        "in-memory network: need 0 <= min_latency <= max_latency");
  }
}

InMemoryNetwork::~InMemoryNetwork() = default;

InMemoryNetwork::BusId InMemoryNetwork::Attach(InMemoryBus* bus) {
  const BusId id = next_bus_++;
  buses_[id] = bus;
  return id;
}

void InMemoryNetwork::Detach(BusId id) { buses_.erase(id); }

InMemoryNetwork::EventKey InMemoryNetwork::Schedule(TimePoint when, Event event) {
  const EventKey key{std::max(when, now_), next_sequence_++};
  events_.emplace(key, std::move(event));
  return key;
}

void InMemoryNetwork::ScheduleAt(TimePoint when, std::function<void()> callback) {
  Schedule(when, Event{0, 0, std::move(callback)});
}

void InMemoryNetwork::Publish(const std::string& channel, const std::uint8_t* data,
                              std::size_t size) {
  auto bytes = std::make_shared<const std::vector<std::uint8_t>>(data, data + size);
  const auto min_us = options_.min_latency.count();
  const auto max_us = options_.max_latency.count();
  for (const auto& [id, bus] : buses_) {
    if (bus->Handlers(channel) == nullptr) continue;
    int copies = 1;
    if (Chance(options_.duplicate)) {
      copies = 2;
      ++duplicated_;
    }
    for (int copy = 0; copy < copies; ++copy) {
      if (Chance(options_.drop)) {
        ++dropped_;
        continue;
      }
      const auto latency = std::chrono::microseconds(
          std::uniform_int_distribution<long long>(min_us, max_us)(rng_));
      const BusId target = id;
      Schedule(now_ + latency, Event{target, 0, [this, target, channel, bytes] {
                                       const auto it = buses_.find(target);
                                       if (it == buses_.end()) return;  // killed meanwhile
                                       const auto* handlers = it->second->Handlers(channel);
                                       // A handler may subscribe more: iterate by index.
                                       for (std::size_t h = 0; h < handlers->size(); ++h) {
                                         (*handlers)[h](bytes->data(), bytes->size());
                                       }
                                       ++delivered_;
                                       if (after_delivery_) after_delivery_();
                                     }});
    }
  }
}

long InMemoryNetwork::RunUntil(const std::function<bool()>& done, long max_events) {
  long ran = 0;
  while (ran < max_events && !events_.empty() && !done()) {
    auto it = events_.begin();
    now_ = it->first.first;
    Event event = std::move(it->second);
    events_.erase(it);
    if (event.owner != 0) {
      const auto bus = buses_.find(event.owner);
      if (bus == buses_.end()) continue;  // its bus is gone
      if (event.timer != 0) bus->second->timers_.erase(event.timer);
    }
    ++ran;
    event.run();
  }
  return ran;
}

InMemoryBus::InMemoryBus(InMemoryNetwork& network, std::string name)
    : network_(network), name_(std::move(name)), id_(network.Attach(this)) {}

InMemoryBus::~InMemoryBus() {
  for (const auto& [timer, key] : timers_) network_.Unschedule(key);
  network_.Detach(id_);
}

bool InMemoryBus::DoPublish(const std::string& channel, const void* data, std::size_t size) {
  network_.Publish(channel, static_cast<const std::uint8_t*>(data), size);
  return true;
}

void InMemoryBus::DoSubscribe(const std::string& channel, RawHandler handler) {
  subscriptions_[channel].push_back(std::move(handler));
}

const std::vector<Bus::RawHandler>* InMemoryBus::Handlers(const std::string& channel) const {
  const auto it = subscriptions_.find(channel);
  return it == subscriptions_.end() ? nullptr : &it->second;
}

Bus::TimerId InMemoryBus::ScheduleAt(TimePoint when, std::function<void()> callback) {
  const TimerId id = next_timer_++;
  timers_[id] = network_.Schedule(when, InMemoryNetwork::Event{id_, id, std::move(callback)});
  return id;
}

void InMemoryBus::Cancel(TimerId id) {
  const auto it = timers_.find(id);
  if (it == timers_.end()) return;
  network_.Unschedule(it->second);
  timers_.erase(it);
}

bool InMemoryBus::Run() {
  network_.RunUntil([this] { return stop_requested_; });
  stop_requested_ = false;
  return false;
}

}  // namespace dlc
