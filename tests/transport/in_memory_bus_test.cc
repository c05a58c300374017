// InMemoryBus and InMemoryNetwork: virtual time, exact channels, timers, seeded loss,
// duplication and reordering, and a destroyed bus hearing nothing more (a killed process).
#include "dlc/transport/in_memory_bus.h"

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/axis_output_t.hpp"
#include "dlc/transport/faulty_bus.h"
#include "dlc/transport/lcm_wire_bounds.h"

namespace dlc {
namespace {

using std::chrono::microseconds;
using std::chrono::milliseconds;

axis_output_t Output(int step) {
  axis_output_t m{};
  m.session = 7;
  m.rep = 1;
  m.step = step;
  m.position = 0.1 * step;
  m.velocity = -1.0 / 3.0;
  return m;
}

// Steps received on "X" by a fresh subscriber when `n` messages are published over `link`.
std::vector<int> Received(const InMemoryLink& link, int n, InMemoryNetwork* counters = nullptr) {
  InMemoryNetwork net(link);
  InMemoryBus sender(net, "sender"), receiver(net, "receiver");
  std::vector<int> steps;
  receiver.Subscribe<axis_output_t>("X", [&](const axis_output_t& m) { steps.push_back(m.step); });
  for (int k = 0; k < n; ++k) sender.Publish("X", Output(k));
  net.RunUntil([] { return false; });
  if (counters != nullptr) {
    EXPECT_EQ(net.delivered(), static_cast<long>(steps.size()));
    EXPECT_EQ(net.delivered() + net.dropped(), n + net.duplicated());
  }
  return steps;
}

TEST(InMemoryBusTest, DeliversEveryFieldToEverySubscriberOfTheChannelOnly) {
  InMemoryNetwork net;
  InMemoryBus a(net, "a"), b(net, "b");
  std::vector<axis_output_t> at_a, at_b;
  int other = 0;
  a.Subscribe<axis_output_t>("AXIS0_OUTPUT", [&](const axis_output_t& m) { at_a.push_back(m); });
  b.Subscribe<axis_output_t>("AXIS0_OUTPUT", [&](const axis_output_t& m) { at_b.push_back(m); });
  b.Subscribe<axis_output_t>("AXIS1_OUTPUT", [&](const axis_output_t&) { ++other; });
  ASSERT_TRUE(a.Publish("AXIS0_OUTPUT", Output(3)));
  net.RunUntil([] { return false; });
  ASSERT_EQ(at_a.size(), 1u);  // the publisher hears itself, as on udpm
  ASSERT_EQ(at_b.size(), 1u);
  EXPECT_EQ(at_b[0].step, 3);
  EXPECT_EQ(at_b[0].position, Output(3).position);  // bit for bit: it travelled as bytes
  EXPECT_EQ(at_b[0].velocity, Output(3).velocity);
  EXPECT_EQ(other, 0);
  EXPECT_EQ(b.messages_delivered(), 1);
  EXPECT_EQ(a.url(), "memory:a");
  EXPECT_THROW(a.Subscribe<axis_output_t>("AXIS.*", [](const axis_output_t&) {}),
               std::invalid_argument);
}

TEST(InMemoryBusTest, UndecodableBytesAreCountedAndNeverDelivered) {
  InMemoryNetwork net;
  InMemoryBus bus(net, "bus");
  int delivered = 0;
  bus.Subscribe<axis_output_t>("X", [&](const axis_output_t&) { ++delivered; });
  const unsigned char garbage[] = {1, 2, 3, 4, 5};
  bus.PublishRaw("X", garbage, sizeof garbage);
  bus.Publish("X", Output(1));
  net.RunUntil([] { return false; });
  EXPECT_EQ(delivered, 1);
  EXPECT_EQ(bus.decode_failures("X"), 1);
}

TEST(InMemoryBusTest, TimeIsVirtualAndJumpsToTheNextEvent) {
  InMemoryNetwork net;
  InMemoryBus bus(net, "bus");
  const auto t0 = bus.Now();
  std::vector<long long> fired_us;
  auto at = [&](long long us) {
    return bus.ScheduleAt(t0 + microseconds(us), [&, us] {
      EXPECT_EQ(bus.Now(), t0 + microseconds(us));
      fired_us.push_back(us);
    });
  };
  at(3000000);  // three virtual seconds: nothing sleeps
  at(5);
  const Bus::TimerId cancelled = at(100);
  at(100);
  bus.Cancel(cancelled);
  bus.Cancel(12345);  // unknown: ignored
  const auto wall_start = std::chrono::steady_clock::now();
  EXPECT_EQ(net.RunUntil([] { return false; }), 3);
  EXPECT_LT(std::chrono::steady_clock::now() - wall_start, std::chrono::seconds(1));
  EXPECT_EQ(fired_us, (std::vector<long long>{5, 100, 3000000}));
}

TEST(InMemoryBusTest, RunReturnsWhenStoppedAndStopBeforeRunEndsItAtOnce) {
  InMemoryNetwork net;
  InMemoryBus bus(net, "bus");
  int ticks = 0;
  std::function<void()> tick = [&] {
    if (++ticks % 5 == 0) bus.Stop();
    bus.ScheduleAt(bus.Now() + milliseconds(1), tick);
  };
  bus.ScheduleAt(bus.Now(), tick);
  EXPECT_FALSE(bus.Run());
  EXPECT_EQ(ticks, 5);
  bus.Stop();
  bus.Run();
  EXPECT_EQ(ticks, 5);
  bus.Run();  // resumes
  EXPECT_EQ(ticks, 10);
}

TEST(InMemoryBusTest, ADestroyedBusHearsNothingAndItsTimersNeverFire) {
  InMemoryNetwork net;
  InMemoryBus sender(net, "sender");
  int heard = 0, fired = 0;
  {
    InMemoryBus victim(net, "victim");
    victim.Subscribe<axis_output_t>("X", [&](const axis_output_t&) { ++heard; });
    victim.ScheduleAt(victim.Now() + milliseconds(1), [&] { ++fired; });
    sender.Publish("X", Output(0));  // in flight when the victim dies
  }
  sender.Publish("X", Output(1));
  net.RunUntil([] { return false; });
  EXPECT_EQ(heard, 0);
  EXPECT_EQ(fired, 0);
}

TEST(InMemoryNetworkTest, LatencyStaysInItsRangeAndReordersButLosesNothing) {
  InMemoryLink link;
  link.min_latency = microseconds(100);
  link.max_latency = microseconds(5000);
  link.seed = 3;
  InMemoryNetwork net(link);
  InMemoryBus sender(net, "sender"), receiver(net, "receiver");
  const auto t0 = net.now();
  std::vector<int> steps;
  receiver.Subscribe<axis_output_t>("X", [&](const axis_output_t& m) {
    const auto latency = net.now() - t0;
    EXPECT_GE(latency, microseconds(100));
    EXPECT_LE(latency, microseconds(5000));
    steps.push_back(m.step);
  });
  for (int k = 0; k < 200; ++k) sender.Publish("X", Output(k));
  net.RunUntil([] { return false; });
  ASSERT_EQ(steps.size(), 200u);
  EXPECT_FALSE(std::is_sorted(steps.begin(), steps.end()));
  std::sort(steps.begin(), steps.end());
  for (int k = 0; k < 200; ++k) EXPECT_EQ(steps[k], k);
}

TEST(InMemoryNetworkTest, LossAndDuplicationFollowTheirProbabilitiesAndTheSeed) {
  InMemoryLink link;
  link.drop = 0.3;
  link.duplicate = 0.1;
  link.seed = 11;
  InMemoryNetwork counters;
  const std::vector<int> first = Received(link, 2000, &counters);
  // Each message: 1.1 copies on average, 70 % of them arrive: 1540, sd about 24; 6 sd.
  EXPECT_GT(first.size(), 1540u - 150u);
  EXPECT_LT(first.size(), 1540u + 150u);
  EXPECT_EQ(Received(link, 2000), first);  // same seed, same deliveries
  link.seed = 12;
  EXPECT_NE(Received(link, 2000), first);
}

TEST(InMemoryNetworkTest, RefusesImpossibleLinks) {
  InMemoryLink bad;
  bad.drop = 1.5;
  EXPECT_THROW(InMemoryNetwork{bad}, std::invalid_argument);
  InMemoryLink backwards;
  backwards.min_latency = microseconds(10);
  backwards.max_latency = microseconds(5);
  EXPECT_THROW(InMemoryNetwork{backwards}, std::invalid_argument);
}

TEST(FaultyBusTest, WrapsAnInMemoryBusToo) {
  InMemoryNetwork net;
  InMemoryBus sender(net, "sender"), plain(net, "receiver");
  FaultPlan plan;
  plan.duplicate = 1;
  FaultyBus receiver(plain, plan);
  std::vector<int> steps;
  receiver.Subscribe<axis_output_t>("X", [&](const axis_output_t& m) { steps.push_back(m.step); });
  for (int k = 0; k < 3; ++k) sender.Publish("X", Output(k));
  net.RunUntil([] { return false; });
  std::sort(steps.begin(), steps.end());
  EXPECT_EQ(steps, (std::vector<int>{0, 0, 1, 1, 2, 2}));
  EXPECT_EQ(receiver.injected_faults().duplicated, 3);
  EXPECT_EQ(receiver.url(), "memory:receiver");
}

}  // namespace
}  // namespace dlc
