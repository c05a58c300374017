// CoordinatorWatch: the first START opens the session (or only the pinned one does); in it, a
// second writer (a coordinator started twice with the same key and --session) is refused while
// the one followed keeps writing, and is followed once that one has been silent for
// kWriterSilence (a restarted coordinator's new instance). Without keys every writer is 0.
#include "dlc/protocol/coordinator_watch.h"

#include <gtest/gtest.h>

namespace dlc {
namespace {

using std::chrono::milliseconds;

TEST(CoordinatorWatchTest, FollowsOneWriterOfItsSessionUntilItFallsSilent) {
  const CoordinatorWatch::TimePoint t0{};
  CoordinatorWatch watch("DLC_REPETITION", std::chrono::seconds(10), t0);
  EXPECT_FALSE(watch.Admit(5, 111, /*may_open=*/false, t0)) << "an END opens nothing";
  EXPECT_TRUE(watch.Admit(5, 111, true, t0));
  EXPECT_EQ(watch.session(), 5);
  EXPECT_FALSE(watch.Admit(6, 111, true, t0)) << "another session";
  // A second coordinator of session 5, heard between the first one's heartbeats: refused.
  for (int i = 1; i <= 40; ++i) {
    EXPECT_FALSE(watch.Admit(5, 222, true, t0 + milliseconds(50 * i - 25)));
    EXPECT_TRUE(watch.Admit(5, 111, true, t0 + milliseconds(50 * i)));
  }
  // The first one is killed at 2 s; its restart (a new instance) is followed after 1 s of silence.
  const auto killed = t0 + milliseconds(2000);
  EXPECT_FALSE(watch.Admit(5, 333, true, killed + milliseconds(900)));
  EXPECT_TRUE(watch.Admit(5, 333, true, killed + CoordinatorWatch::kWriterSilence));
  EXPECT_FALSE(watch.Admit(5, 111, true, killed + milliseconds(1050)))
      << "the former instance no longer steers the run";
  EXPECT_EQ(watch.deadline(), killed + CoordinatorWatch::kWriterSilence + std::chrono::seconds(10));
}

TEST(CoordinatorWatchTest, WithoutKeysEveryWriterIsOneAndAPinnedSessionOpensAlone) {
  const CoordinatorWatch::TimePoint t0{};
  CoordinatorWatch watch("DLC_REPETITION", std::chrono::seconds(10), t0);
  watch.Pin(7);
  EXPECT_FALSE(watch.Admit(5, 0, true, t0));
  EXPECT_FALSE(watch.Admit(5, 0, false, t0));
  EXPECT_FALSE(watch.bound());
  EXPECT_TRUE(watch.Admit(7, 0, true, t0));
  EXPECT_TRUE(watch.Admit(7, 0, true, t0 + milliseconds(1)));
}

TEST(CoordinatorWatchTest, APinnedSessionIsOpenedByAnyOfItsMessages) {
  // An ABORT of the pinned session heard before its START (the receiver subscribed in between)
  // is the run's: it must reach the endpoint, which then ends at once.
  const CoordinatorWatch::TimePoint t0{};
  CoordinatorWatch watch("DLC_REPETITION", std::chrono::seconds(10), t0);
  watch.Pin(7);
  EXPECT_TRUE(watch.Admit(7, 0, /*may_open=*/false, t0 + milliseconds(3)));
  EXPECT_TRUE(watch.bound());
  EXPECT_EQ(watch.session(), 7);
  EXPECT_EQ(watch.deadline(), t0 + milliseconds(3) + std::chrono::seconds(10));
}

}  // namespace
}  // namespace dlc
