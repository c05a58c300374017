#include "dlc/transport/timer_queue.h"

#include <chrono>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace dlc {
namespace {

using std::chrono::milliseconds;

// Runs what is due at `now` the way LcmBus does: DueAt, then Take one by one.
void RunDue(TimerQueue& queue, TimerQueue::TimePoint now) {
  for (const TimerQueue::TimerId id : queue.DueAt(now)) {
    if (auto callback = queue.Take(id)) (*callback)();
  }
}

TEST(TimerQueueTest, DueTimersRunEarliestFirstAndTiesInSchedulingOrder) {
  TimerQueue queue;
  const TimerQueue::TimePoint t0{};
  std::vector<std::string> ran;
  queue.Schedule(t0 + milliseconds(30), [&] { ran.push_back("30"); });
  queue.Schedule(t0 + milliseconds(10), [&] { ran.push_back("10 first"); });
  queue.Schedule(t0 + milliseconds(10), [&] { ran.push_back("10 second"); });
  queue.Schedule(t0 + milliseconds(20), [&] { ran.push_back("20"); });
  EXPECT_EQ(queue.earliest(), t0 + milliseconds(10));

  RunDue(queue, t0 + milliseconds(9));
  EXPECT_TRUE(ran.empty());
  RunDue(queue, t0 + milliseconds(20));
  EXPECT_EQ(ran, (std::vector<std::string>{"10 first", "10 second", "20"}));
  EXPECT_EQ(queue.size(), 1u);
  EXPECT_EQ(queue.earliest(), t0 + milliseconds(30));
}

TEST(TimerQueueTest, CancelledTimersNeverRunAndUnknownIdsAreIgnored) {
  TimerQueue queue;
  const TimerQueue::TimePoint t0{};
  int ran = 0;
  const TimerQueue::TimerId early = queue.Schedule(t0 + milliseconds(1), [&] { ran += 1; });
  queue.Schedule(t0 + milliseconds(5), [&] { ran += 10; });
  queue.Cancel(early);
  queue.Cancel(early);     // twice
  queue.Cancel(12345);     // never scheduled
  EXPECT_EQ(queue.earliest(), t0 + milliseconds(5));  // the cancelled one no longer counts
  RunDue(queue, t0 + milliseconds(100));
  EXPECT_EQ(ran, 10);
  EXPECT_EQ(queue.earliest(), std::nullopt);
  EXPECT_FALSE(queue.Take(early).has_value());
}

TEST(TimerQueueTest, ACallbackCancelsALaterDueOneAndScheduledOnesWaitForTheNextRound) {
  TimerQueue queue;
  const TimerQueue::TimePoint t0{};
  std::vector<std::string> ran;
  TimerQueue::TimerId second = 0;
  queue.Schedule(t0 + milliseconds(1), [&] {
    ran.push_back("first");
    queue.Cancel(second);  // due as well, but cancelled before its turn
    queue.Schedule(t0, [&] { ran.push_back("scheduled by first"); });  // due at once
  });
  second = queue.Schedule(t0 + milliseconds(2), [&] { ran.push_back("second"); });
  RunDue(queue, t0 + milliseconds(2));
  EXPECT_EQ(ran, (std::vector<std::string>{"first"}));
  RunDue(queue, t0 + milliseconds(2));
  EXPECT_EQ(ran, (std::vector<std::string>{"first", "scheduled by first"}));
  EXPECT_EQ(queue.size(), 0u);
}

}  // namespace
}  // namespace dlc
