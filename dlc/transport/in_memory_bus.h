#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "dlc/transport/bus.h"

namespace dlc {

class InMemoryBus;

/// How an InMemoryNetwork's links behave (see InMemoryNetwork).
struct InMemoryLink {
  double drop = 0.0;       ///< probability that a copy is lost, in [0, 1]
  double duplicate = 0.0;  ///< probability that a message's copy is delivered twice, in [0, 1]
  std::chrono::microseconds min_latency{10};  ///< shortest delivery delay, ≥ 0
  std::chrono::microseconds max_latency{10};  ///< longest delivery delay, ≥ min_latency
  std::uint64_t seed = 1;  ///< seeds the one generator of every draw
};

/// A deterministic network in virtual time for InMemoryBus endpoints: every message published
/// on a channel goes, as its own copy, to every subscriber of that channel on every attached bus
/// (the publisher's own included, like LCM's udpm), after a latency drawn uniformly from
/// [min_latency, max_latency] (so messages get reordered). Each copy is duplicated with
/// probability `duplicate` and each resulting copy lost with probability `drop`. All draws come
/// from one generator seeded with `seed`: the same sequence of publications gives the same
/// deliveries. Nothing sleeps: time jumps to the next event.
class InMemoryNetwork {
 public:
  using TimePoint = BusClock::time_point;  ///< a moment of virtual time

  using Options = InMemoryLink;  ///< how the links behave

  /// Throws std::invalid_argument for probabilities outside [0, 1] or a latency range that is
  /// negative or empty.
  explicit InMemoryNetwork(Options options = {});
  ~InMemoryNetwork();
  InMemoryNetwork(const InMemoryNetwork&) = delete;
  InMemoryNetwork& operator=(const InMemoryNetwork&) = delete;

  /// The virtual time: that of the last event run (the clock's epoch before any).
  TimePoint now() const { return now_; }
  /// Calls `callback` at `when` (virtual time), outside any bus: e.g. a test restarting a
  /// process. Not cancellable.
  void ScheduleAt(TimePoint when, std::function<void()> callback);
  /// Called after every message delivered (e.g. to kill a process at a random moment).
  void SetAfterEachDelivery(std::function<void()> hook) { after_delivery_ = std::move(hook); }

  /// Runs events in time order until `done()` holds, no event is left, or `max_events` ran.
  /// Returns the number of events run.
  long RunUntil(const std::function<bool()>& done, long max_events = 100000000);

  long delivered() const { return delivered_; }  ///< copies handed to a bus's handlers
  long dropped() const { return dropped_; }  ///< copies lost (`drop`)
  long duplicated() const { return duplicated_; }  ///< messages sent twice to a bus (`duplicate`)

 private:
  friend class InMemoryBus;
  using BusId = std::uint64_t;
  using EventKey = std::pair<TimePoint, std::uint64_t>;  // time, then order of scheduling
  struct Event {
    BusId owner = 0;     // 0: the network's own; else dropped if that bus is gone
    std::uint64_t timer = 0;  // a bus's timer id (cancellable), 0 for deliveries
    std::function<void()> run;
  };

  BusId Attach(InMemoryBus* bus);
  void Detach(BusId id);
  EventKey Schedule(TimePoint when, Event event);
  void Unschedule(const EventKey& key) { events_.erase(key); }
  void Publish(const std::string& channel, const std::uint8_t* data, std::size_t size);
  bool Chance(double p) { return p > 0 && std::uniform_real_distribution<double>(0, 1)(rng_) < p; }

  Options options_;
  std::mt19937_64 rng_;
  TimePoint now_{};
  std::uint64_t next_sequence_ = 0;
  std::map<EventKey, Event> events_;
  std::map<BusId, InMemoryBus*> buses_;
  BusId next_bus_ = 1;
  std::function<void()> after_delivery_;
  long delivered_ = 0, dropped_ = 0, duplicated_ = 0;
};

/// One endpoint's bus on an InMemoryNetwork: what a process's LcmBus is over udpm, in virtual
/// time. Run() runs the whole network (every bus's handlers and timers) until this bus is
/// stopped or nothing is left to happen. Destroying the bus detaches it: messages and timers
/// still queued for it are dropped, as for a process that was killed.
/// Precondition: the network outlives the bus.
class InMemoryBus final : public Bus {
 public:
  /// Attaches a bus named `name` (its url() is "memory:NAME") to `network`.
  InMemoryBus(InMemoryNetwork& network, std::string name);
  ~InMemoryBus() override;

  TimePoint Now() const override { return network_.now(); }
  TimerId ScheduleAt(TimePoint when, std::function<void()> callback) override;
  void Cancel(TimerId id) override;
  /// Always returns false (there are no signals in virtual time).
  bool Run() override;
  void Stop() override { stop_requested_ = true; }
  std::string url() const override { return "memory:" + name_; }

 private:
  friend class InMemoryNetwork;
  bool DoPublish(const std::string& channel, const void* data, std::size_t size) override;
  void DoSubscribe(const std::string& channel, RawHandler handler) override;
  /// The handlers of `channel` (empty when none).
  const std::vector<RawHandler>* Handlers(const std::string& channel) const;

  InMemoryNetwork& network_;
  std::string name_;
  InMemoryNetwork::BusId id_;
  std::map<std::string, std::vector<RawHandler>> subscriptions_;
  std::map<TimerId, InMemoryNetwork::EventKey> timers_;
  TimerId next_timer_ = 1;
  bool stop_requested_ = false;
};

}  // namespace dlc
