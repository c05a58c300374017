// LcmBus over memq:// (in-process, no network): round trips, exact channels, decode-failure
// counting, timers and signals on the same loop, a burst delivered whole; FaultyBus's injected
// faults over it. The udpm parts (no-route error, ping-pong between two processes, a burst over
// udpm and mpudpm) run in a forked child inside a private network namespace and are skipped
// when namespaces are unavailable.
#include "dlc/transport/lcm_bus.h"

#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/axis_input_t.hpp"
#include "dlc/axis_output_t.hpp"
#include "dlc/axis_report_t.hpp"
#include "dlc/protocol/channels.h"
#include "dlc/transport/faulty_bus.h"
#include "dlc/transport/lcm_wire_bounds.h"
#include "dlc/transport/ping_pong.h"
#include "dlc/transport/process_bus.h"
#include "dlc/transport/private_netns.h"

namespace dlc {
namespace {

constexpr char kMemq[] = "memq://";

axis_output_t MakeOutput(int step) {
  axis_output_t m{};
  m.utime = 1234567;
  m.session = 0x1122334455667788LL;
  m.rep = 3;
  m.step = step;
  m.position = 0.25 * step - 1.0 / 3.0;
  m.velocity = -7.5;
  return m;
}

std::vector<std::uint8_t> Encode(const axis_output_t& m) {
  std::vector<std::uint8_t> bytes(m.getEncodedSize());
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

// Runs `node` until a handler stops it, with a safety deadline (a bus timer) so the test always
// ends. Returns false if the deadline, not a handler, ended the run.
bool RunBounded(Bus& node, std::chrono::milliseconds limit = std::chrono::seconds(5)) {
  bool timed_out = false;
  const Bus::TimerId deadline = node.ScheduleAt(node.Now() + limit, [&] {
    timed_out = true;
    node.Stop();
  });
  node.Run();
  node.Cancel(deadline);
  return !timed_out;
}

// Runs `node` until `done()` holds (checked every millisecond), at most 10 s. Returns done().
bool RunUntil(Bus& node, const std::function<bool()>& done) {
  const auto deadline = node.Now() + std::chrono::seconds(10);
  std::function<void()> check = [&] {
    if (done() || node.Now() > deadline) {
      node.Stop();
      return;
    }
    node.ScheduleAt(node.Now() + std::chrono::milliseconds(1), check);
  };
  node.ScheduleAt(node.Now(), check);
  node.Run();
  return done();
}

// A sentinel message after the ones under test: when it arrives, everything before it has been
// dispatched (memq keeps order), so a test can assert what was and wasn't delivered.
void PublishSentinelAndRun(Bus& node) {
  bool seen = false;
  node.Subscribe<axis_input_t>("SENTINEL", [&](const axis_input_t&) {
    seen = true;
    node.Stop();
  });
  node.Publish("SENTINEL", axis_input_t{});
  ASSERT_TRUE(RunBounded(node));
  ASSERT_TRUE(seen);
}

TEST(ChannelsTest, NamesFollowTheProtocol) {
  EXPECT_EQ(RepetitionChannel(), "DLC_REPETITION");
  EXPECT_EQ(PlantStatusChannel(), "PLANT_STATUS");
  EXPECT_EQ(AxisOutputChannel(0), "AXIS0_OUTPUT");
  EXPECT_EQ(AxisInputChannel(1), "AXIS1_INPUT");
  EXPECT_EQ(AxisReportChannel(12), "AXIS12_REPORT");
  EXPECT_THROW(AxisOutputChannel(-1), std::invalid_argument);
}

TEST(LcmBusTest, RoundTripDeliversEveryField) {
  LcmBus node(kMemq);
  std::vector<axis_output_t> received;
  node.Subscribe<axis_output_t>(AxisOutputChannel(0), [&](const axis_output_t& m) {
    received.push_back(m);
    if (received.size() == 2) node.Stop();
  });
  ASSERT_TRUE(node.Publish(AxisOutputChannel(0), MakeOutput(4)));
  ASSERT_TRUE(node.Publish(AxisOutputChannel(0), MakeOutput(5)));
  ASSERT_TRUE(RunBounded(node));
  ASSERT_EQ(received.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const axis_output_t expected = MakeOutput(4 + i);
    EXPECT_EQ(received[i].utime, expected.utime);
    EXPECT_EQ(received[i].session, expected.session);
    EXPECT_EQ(received[i].rep, expected.rep);
    EXPECT_EQ(received[i].step, expected.step);
    EXPECT_EQ(received[i].position, expected.position);  // bit-exact: doubles travel as bytes
    EXPECT_EQ(received[i].velocity, expected.velocity);
  }
  EXPECT_EQ(node.messages_delivered(), 2);
  EXPECT_EQ(node.decode_failures(), 0);
  EXPECT_EQ(node.publish_failures(), 0);
  EXPECT_EQ(node.url(), "memq://");
}

TEST(LcmBusTest, VariableLengthMessageRoundTrips) {
  LcmBus node(kMemq);
  axis_report_t sent{};
  sent.session = 9;
  sent.rep = 2;
  sent.axis = 1;
  sent.num_samples = 4;
  sent.desired = {0.0, 0.1, 0.2, 0.3};
  sent.output = {0.0, 0.11, 0.19, 0.31};
  sent.num_inputs = 3;
  sent.input = {1.0, -2.0, 3.5};
  sent.held = {0, 1, 0};
  axis_report_t got{};
  node.Subscribe<axis_report_t>(AxisReportChannel(1), [&](const axis_report_t& m) {
    got = m;
    node.Stop();
  });
  node.Publish(AxisReportChannel(1), sent);
  ASSERT_TRUE(RunBounded(node));
  EXPECT_EQ(got.desired, sent.desired);
  EXPECT_EQ(got.output, sent.output);
  EXPECT_EQ(got.input, sent.input);
  EXPECT_EQ(got.held, sent.held);
  EXPECT_EQ(got.axis, 1);
}

TEST(LcmBusTest, EveryHandlerOfAChannelGetsTheMessage) {
  LcmBus node(kMemq);
  int first = 0, second = 0;
  node.Subscribe<axis_output_t>("X", [&](const axis_output_t&) { ++first; });
  node.Subscribe<axis_output_t>("X", [&](const axis_output_t&) { ++second; });
  node.Publish("X", MakeOutput(0));
  PublishSentinelAndRun(node);
  EXPECT_EQ(first, 1);
  EXPECT_EQ(second, 1);
}

TEST(LcmBusTest, UndecodableMessagesAreCountedAndNeverDelivered) {
  LcmBus node(kMemq);
  const std::string channel = AxisOutputChannel(0);
  std::vector<int> delivered_steps;
  node.Subscribe<axis_output_t>(channel,
                                [&](const axis_output_t& m) { delivered_steps.push_back(m.step); });

  const std::vector<std::uint8_t> garbage = {0xde, 0xad, 0xbe, 0xef, 0x01, 0x02, 0x03};
  std::vector<std::uint8_t> truncated = Encode(MakeOutput(1));
  truncated.pop_back();
  std::vector<std::uint8_t> trailing = Encode(MakeOutput(2));
  trailing.push_back(0);
  axis_input_t wrong_type{};  // another type's fingerprint on this channel
  wrong_type.step = 3;

  node.PublishRaw(channel, garbage.data(), garbage.size());
  node.PublishRaw(channel, truncated.data(), truncated.size());
  node.PublishRaw(channel, trailing.data(), trailing.size());
  node.Publish(channel, wrong_type);
  node.Publish(channel, MakeOutput(7));  // the only valid one
  PublishSentinelAndRun(node);

  EXPECT_EQ(delivered_steps, std::vector<int>{7});
  EXPECT_EQ(node.decode_failures(), 4);
  EXPECT_EQ(node.decode_failures(channel), 4);
  EXPECT_EQ(node.decode_failures("SENTINEL"), 0);
  EXPECT_EQ(node.messages_delivered(), 2);  // the valid output and the sentinel
}

TEST(LcmBusTest, SubscriptionsAreExactNamesNotPatterns) {
  LcmBus node(kMemq);
  int delivered = 0;
  node.Subscribe<axis_output_t>("AXIS1_OUTPUT", [&](const axis_output_t&) { ++delivered; });
  for (const char* other : {"AXIS10_OUTPUT", "AXIS1_OUTPUTS", "XAXIS1_OUTPUT", "AXIS0_OUTPUT"}) {
    node.Publish(other, MakeOutput(0));
  }
  node.Publish("AXIS1_OUTPUT", MakeOutput(0));
  PublishSentinelAndRun(node);
  EXPECT_EQ(delivered, 1);

  auto ignore = [](const axis_output_t&) {};
  for (const char* pattern : {"AXIS.*", "AXIS[01]_OUTPUT", "", "A B", "A|B"}) {
    EXPECT_THROW(node.Subscribe<axis_output_t>(pattern, ignore), std::invalid_argument) << pattern;
  }
}

TEST(LcmBusTest, TimersAndMessagesShareOneLoopAndRunResumes) {
  LcmBus node(kMemq);
  std::vector<std::string> events;
  boost::asio::steady_timer first_timer(node.io(), std::chrono::milliseconds(1));
  boost::asio::steady_timer second_timer(node.io());
  first_timer.async_wait([&](const boost::system::error_code& e) {
    if (e) return;
    events.push_back("timer");
    node.Publish("TICK", MakeOutput(1));  // published from a timer, handled on the same loop
  });
  node.Subscribe<axis_output_t>("TICK", [&](const axis_output_t&) {
    events.push_back("tick");
    second_timer.expires_after(std::chrono::milliseconds(1));
    second_timer.async_wait([&](const boost::system::error_code& e) {
      if (e) return;
      events.push_back("second timer");
      node.Stop();
    });
    node.Stop();  // leaves second_timer pending
  });
  EXPECT_FALSE(node.Run());
  EXPECT_EQ(events, (std::vector<std::string>{"timer", "tick"}));
  EXPECT_FALSE(node.Run());  // resumes: the pending timer still fires
  EXPECT_EQ(events, (std::vector<std::string>{"timer", "tick", "second timer"}));
}

TEST(LcmBusTest, BusTimersFireInOrderNotBeforeTheirTimeAndCancelledOnesNever) {
  LcmBus node(kMemq);
  using std::chrono::milliseconds;
  const Bus::TimePoint start = node.Now();
  std::vector<std::string> events;
  std::vector<Bus::TimePoint> fired_at;
  auto record = [&](const std::string& name) {
    events.push_back(name);
    fired_at.push_back(node.Now());
  };
  // As an endpoint moves its deadline later at every message: cancel the armed one, schedule
  // a later one. The cancelled moment wakes the loop for nothing; nothing runs early.
  const Bus::TimerId moved = node.ScheduleAt(start + milliseconds(2), [&] { record("moved"); });
  node.Cancel(moved);
  node.ScheduleAt(start + milliseconds(20), [&] {
    record("later");
    node.Stop();
  });
  node.ScheduleAt(start + milliseconds(8), [&] { record("earlier, scheduled last"); });
  EXPECT_FALSE(node.Run());
  EXPECT_EQ(events, (std::vector<std::string>{"earlier, scheduled last", "later"}));
  ASSERT_EQ(fired_at.size(), 2u);
  EXPECT_GE(fired_at[0], start + milliseconds(8));
  EXPECT_GE(fired_at[1], start + milliseconds(20));
}

// Messages published from `sender` on channel "BURST" all at once, received on `receiver`
// (the same bus or another one): the steps delivered, in order, once `n` have arrived or 10 s
// have passed, and whether a timer due at the start ran before the burst's last message.
struct BurstResult {
  std::vector<int> steps;
  bool timer_ran_before_last = false;
};

BurstResult DeliverBurst(Bus& sender, Bus& receiver, int n) {
  BurstResult result;
  bool timer_ran = false;
  receiver.Subscribe<axis_output_t>("BURST", [&](const axis_output_t& m) {
    result.steps.push_back(m.step);
    if (static_cast<int>(result.steps.size()) == n) {
      result.timer_ran_before_last = timer_ran;
      receiver.Stop();
    }
  });
  for (int k = 0; k < n; ++k) sender.Publish("BURST", MakeOutput(k));
  receiver.ScheduleAt(receiver.Now(), [&] { timer_ran = true; });
  RunBounded(receiver, std::chrono::seconds(10));
  return result;
}

std::vector<int> Steps(int n) {
  std::vector<int> steps(n);
  for (int k = 0; k < n; ++k) steps[k] = k;
  return steps;
}

// LCM signals queued messages with one byte in a pipe, not one per message, and LcmBus handles
// one message per wake-up: a burst queued before the loop runs must still come out whole (a
// message left queued with no wake-up to come would hang here), and a due timer gets its turn
// before the burst is through.
TEST(LcmBusTest, BurstQueuedBeforeRunIsDeliveredWholeInOrderAndTimersInterleave) {
  LcmBus node(kMemq);
  const BurstResult burst = DeliverBurst(node, node, 500);
  EXPECT_EQ(burst.steps, Steps(500));
  EXPECT_TRUE(burst.timer_ran_before_last);
}

TEST(LcmBusTest, StopInAHandlerLeavesTheQueuedMessagesToTheNextRun) {
  LcmBus node(kMemq);
  std::vector<int> steps;
  node.Subscribe<axis_output_t>("X", [&](const axis_output_t& m) {
    steps.push_back(m.step);
    if (m.step == 0 || m.step == 2) node.Stop();
  });
  for (int k = 0; k < 3; ++k) node.Publish("X", MakeOutput(k));
  EXPECT_TRUE(RunBounded(node));
  EXPECT_EQ(steps, (std::vector<int>{0}));
  EXPECT_TRUE(RunBounded(node));
  EXPECT_EQ(steps, (std::vector<int>{0, 1, 2}));
}

TEST(LcmBusTest, StopBeforeRunEndsTheNextRunAtOnce) {
  LcmBus node(kMemq);
  bool fired = false;
  boost::asio::steady_timer timer(node.io(), std::chrono::seconds(10));
  timer.async_wait([&](const boost::system::error_code& e) { fired = !e; });
  node.Stop();
  EXPECT_FALSE(node.Run());
  EXPECT_FALSE(fired);
}

TEST(LcmBusTest, SigtermEndsRunAndSaysSo) {
  LcmBus node(kMemq);
  boost::asio::post(node.io(), [] { std::raise(SIGTERM); });
  bool timed_out = false;
  boost::asio::steady_timer deadline(node.io(), std::chrono::seconds(5));
  deadline.async_wait([&](const boost::system::error_code& e) {
    if (!e) {
      timed_out = true;
      node.Stop();
    }
  });
  EXPECT_TRUE(node.Run());
  EXPECT_FALSE(timed_out);
}

TEST(LcmBusTest, HandlerExceptionLeavesRunAndTheNodeKeepsWorking) {
  LcmBus node(kMemq);
  int good = 0;
  node.Subscribe<axis_output_t>("BAD", [](const axis_output_t&) {
    throw std::runtime_error("handler failed");
  });
  node.Subscribe<axis_output_t>("GOOD", [&](const axis_output_t&) {
    ++good;
    node.Stop();
  });
  node.Publish("BAD", MakeOutput(0));
  try {
    RunBounded(node);
    FAIL() << "the handler's exception did not leave Run()";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "handler failed");
  }
  node.Publish("GOOD", MakeOutput(0));
  EXPECT_TRUE(RunBounded(node));
  EXPECT_EQ(good, 1);
}

TEST(LcmBusTest, BadUrlIsOneClearError) {
  try {
    LcmBus node("nosuchprovider://x");
    FAIL() << "constructed an LcmBus on a bogus URL";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nosuchprovider://x"), std::string::npos) << e.what();
  }
}

// --- injected receive faults (memq: the only losses are the injected ones) ---------------------

// Publishes steps 0..n-1 on "X" and runs until the sentinel; returns the steps delivered.
std::vector<int> DeliveredSteps(Bus& node, int n) {
  std::vector<int> steps;
  node.Subscribe<axis_output_t>("X", [&](const axis_output_t& m) { steps.push_back(m.step); });
  for (int k = 0; k < n; ++k) node.Publish("X", MakeOutput(k));
  PublishSentinelAndRun(node);
  return steps;
}

TEST(FaultPlanTest, ParsesEveryKeyAndRejectsNonsense) {
  const FaultPlan plan = FaultPlan::Parse("drop=0.1,duplicate=0.25,delay=0.5,max_delay_ms=2.5,seed=9");
  EXPECT_EQ(plan.drop, 0.1);
  EXPECT_EQ(plan.duplicate, 0.25);
  EXPECT_EQ(plan.delay, 0.5);
  EXPECT_EQ(plan.max_delay, std::chrono::microseconds(2500));
  EXPECT_EQ(plan.seed, 9u);
  EXPECT_TRUE(plan.active());
  EXPECT_FALSE(FaultPlan::Parse("").active());
  EXPECT_FALSE(FaultPlan::Parse("seed=3").active());
  for (const char* bad : {"drop=1.5", "drop=-0.1", "drop=x", "drop", "lose=0.1", "delay=0.5",
                          "seed=1.5", "max_delay_ms=-1"}) {
    EXPECT_THROW(FaultPlan::Parse(bad), std::invalid_argument) << bad;
  }
}

TEST(FaultyBusTest, DropOneLosesEverythingOfThatSubscription) {
  LcmBus lcm(kMemq);
  FaultPlan plan;
  plan.drop = 1;
  FaultyBus node(lcm, plan);
  std::vector<int> steps;
  node.Subscribe<axis_output_t>("X", [&](const axis_output_t& m) { steps.push_back(m.step); });
  for (int k = 0; k < 10; ++k) node.Publish("X", MakeOutput(k));
  // A sentinel would be dropped too: run until every message is accounted for.
  ASSERT_TRUE(RunUntil(node, [&] { return node.injected_faults().dropped == 10; }));
  EXPECT_TRUE(steps.empty());
  EXPECT_EQ(node.injected_faults().dropped, 10);
  EXPECT_EQ(node.messages_delivered(), 0);
}

TEST(FaultyBusTest, DuplicateOneDeliversEachMessageTwiceInOrder) {
  LcmBus lcm(kMemq);
  FaultPlan plan;
  plan.duplicate = 1;
  FaultyBus node(lcm, plan);
  EXPECT_EQ(DeliveredSteps(node, 4), (std::vector<int>{0, 0, 1, 1, 2, 2, 3, 3}));
  EXPECT_EQ(node.injected_faults().duplicated, 5);  // and the sentinel
}

TEST(FaultyBusTest, RandomDropsFollowTheProbability) {
  LcmBus lcm(kMemq);
  FaultPlan plan;
  plan.drop = 0.3;
  plan.seed = 11;
  FaultyBus node(lcm, plan);
  constexpr int n = 2000;
  std::vector<int> steps;
  node.Subscribe<axis_output_t>("X", [&](const axis_output_t& m) { steps.push_back(m.step); });
  for (int k = 0; k < n; ++k) node.Publish("X", MakeOutput(k));
  ASSERT_TRUE(RunUntil(node, [&] {
    return static_cast<long>(steps.size()) + node.injected_faults().dropped == n;
  }));
  // Binomial(2000, 0.7): mean 1400, sd 20.5; 6 sd either way.
  EXPECT_GT(steps.size(), 1400u - 123u);
  EXPECT_LT(steps.size(), 1400u + 123u);
  EXPECT_TRUE(std::is_sorted(steps.begin(), steps.end()));  // losses do not reorder
}

TEST(FaultyBusTest, DelaysReorderButLoseNothing) {
  LcmBus lcm(kMemq);
  FaultPlan plan;
  plan.delay = 0.5;
  plan.max_delay = std::chrono::milliseconds(5);
  FaultyBus node(lcm, plan);
  constexpr int n = 200;
  std::vector<int> steps;
  node.Subscribe<axis_output_t>("X", [&](const axis_output_t& m) {
    steps.push_back(m.step);
    if (static_cast<int>(steps.size()) == n) node.Stop();
  });
  for (int k = 0; k < n; ++k) node.Publish("X", MakeOutput(k));
  ASSERT_TRUE(RunBounded(node));
  ASSERT_EQ(steps.size(), static_cast<std::size_t>(n));
  EXPECT_FALSE(std::is_sorted(steps.begin(), steps.end()));
  std::vector<int> sorted = steps;
  std::sort(sorted.begin(), sorted.end());
  for (int k = 0; k < n; ++k) EXPECT_EQ(sorted[k], k);  // each exactly once
  EXPECT_GT(node.injected_faults().delayed, 0);
}

TEST(FaultyBusTest, SameSeedSameDecisions) {
  auto run = [](std::uint64_t seed) {
    LcmBus lcm(kMemq);
    FaultPlan plan;
    plan.drop = 0.5;
    plan.duplicate = 0.2;
    plan.seed = seed;
    FaultyBus node(lcm, plan);
    std::vector<int> steps;
    node.Subscribe<axis_output_t>("X", [&](const axis_output_t& m) { steps.push_back(m.step); });
    for (int k = 0; k < 100; ++k) node.Publish("X", MakeOutput(k));
    const bool complete = RunUntil(node, [&] {
      const auto& f = node.injected_faults();
      return static_cast<long>(steps.size()) + f.dropped == 100 + f.duplicated;
    });
    EXPECT_TRUE(complete);
    return steps;
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

TEST(FaultyBusTest, EnvironmentPlanAppliesToProcessBuses) {
  ::setenv("DLC_LCM_FAULTS", "duplicate=1", 1);
  ProcessBus node(kMemq, "test", std::nullopt);
  ::unsetenv("DLC_LCM_FAULTS");
  EXPECT_EQ(DeliveredSteps(node.bus(), 2), (std::vector<int>{0, 0, 1, 1}));
  EXPECT_EQ(node.bus().injected_faults().duplicated, 3);  // and the sentinel
  ProcessBus plain(kMemq, "test", std::nullopt);
  EXPECT_EQ(DeliveredSteps(plain.bus(), 2), (std::vector<int>{0, 1}));
  ::setenv("DLC_LCM_FAULTS", "drop=2", 1);
  EXPECT_THROW(ProcessBus bad(kMemq, "test", std::nullopt), std::invalid_argument);
  ::unsetenv("DLC_LCM_FAULTS");
}

// The udpm tests need a private network namespace; they run in a forked child (death-test
// style) so that this process's network stays as it was.
bool CanCreateNetworkNamespaces() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(::unshare(CLONE_NEWNET) == 0 || EnterPrivateNetworkNamespace().empty() ? 0 : 1);
  int status = 0;
  ::waitpid(child, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// In the forked child: a private namespace with lo and its multicast route, or exit 2 saying
// why.
void EnterPrivateNetworkNamespaceOrExit() {
  const std::string error = EnterPrivateNetworkNamespace();
  if (!error.empty()) {
    std::fprintf(stderr, "%s\n", error.c_str());
    ::_exit(2);
  }
}

TEST(LcmBusUdpmTest, NoMulticastRouteNamesTheFix) {
  if (!CanCreateNetworkNamespaces()) GTEST_SKIP() << "no network namespaces here";
  EXPECT_EXIT(
      {
        // A fresh namespace has lo down and no route at all: udpm cannot start.
        if (::unshare(CLONE_NEWNET) != 0) ::_exit(2);
        try {
          LcmBus node("udpm://239.255.76.67:7667?ttl=0");
        } catch (const std::runtime_error& e) {
          std::fprintf(stderr, "%s\n", e.what());
          ::_exit(0);
        }
        ::_exit(1);
      },
      ::testing::ExitedWithCode(0), "udpm needs a multicast route: run inside scripts/in_netns");
}

TEST(LcmBusUdpmTest, PingPongBetweenTwoProcessesCompletes) {
  if (!CanCreateNetworkNamespaces()) GTEST_SKIP() << "no network namespaces here";
  EXPECT_EXIT(
      {
        EnterPrivateNetworkNamespaceOrExit();
        PingPongOptions options;
        options.round_trips = 300;
        options.warmup = 20;
        options.timeout = std::chrono::seconds(20);
        const PingPongResult r = MeasureLcmPingPong(options);
        std::fprintf(stderr, "round trips %ld in %.6f s\n", r.round_trips, r.seconds);
        ::_exit(r.round_trips == 300 && r.seconds > 0 ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "round trips 300 in");
}

// Three echo processes, each on its own channels: every round takes all three answers (a round
// ended on fewer would count fewer; an echo answering on another's channel would never end it).
TEST(LcmBusUdpmTest, FanOutPingPongToThreeEchoesCompletes) {
  if (!CanCreateNetworkNamespaces()) GTEST_SKIP() << "no network namespaces here";
  EXPECT_EXIT(
      {
        EnterPrivateNetworkNamespaceOrExit();
        EXPECT_EQ(PingChannel(2, 3), "DLC_PING2");
        EXPECT_EQ(PongChannel(0, 1), "DLC_PONG");
        PingPongOptions options;
        options.echoes = 3;
        options.round_trips = 300;
        options.warmup = 20;
        options.timeout = std::chrono::seconds(20);
        const PingPongResult r = MeasureLcmPingPong(options);
        std::fprintf(stderr, "rounds %ld in %.6f s, %ld answers\n", r.round_trips, r.seconds,
                     r.pongs);
        ::_exit(r.round_trips == 300 && r.pongs == 3 * 300 && r.seconds > 0 &&
                        !::testing::Test::HasFailure()
                    ? 0
                    : 1);
      },
      ::testing::ExitedWithCode(0), "rounds 300 in");
}

// The burst of BurstQueuedBeforeRun... over multicast, where LCM's own receive thread queues
// the datagrams as they come while the loop is not running: another bus (its own LCM, sockets
// and receive thread) publishes 100 messages (well inside a socket's receive buffer), the
// receiver gets every one, in order, once its loop runs.
TEST(LcmBusUdpmTest, BurstFromAnotherBusIsDeliveredWholeOverUdpmAndMpudpm) {
  if (!CanCreateNetworkNamespaces()) GTEST_SKIP() << "no network namespaces here";
  EXPECT_EXIT(
      {
        EnterPrivateNetworkNamespaceOrExit();
        for (const char* url : {"udpm://239.255.76.67:7667?ttl=0",
                                "mpudpm://239.255.76.67:7667?ttl=0"}) {
          LcmBus sender(url);
          LcmBus receiver(url);
          const BurstResult burst = DeliverBurst(sender, receiver, 100);
          if (burst.steps != Steps(100)) {
            std::fprintf(stderr, "%s: %zu of 100 delivered\n", url, burst.steps.size());
            ::_exit(1);
          }
        }
        std::fprintf(stderr, "both bursts whole\n");
        ::_exit(0);
      },
      ::testing::ExitedWithCode(0), "both bursts whole");
}

}  // namespace
}  // namespace dlc
