// CoordinatorCensus: a second coordinator on DLC_REPETITION is named once, by its session (or,
// in one session, as a second writer with the coordinator's key); a restarted coordinator or
// a run that ended before the next began is not.
#include "dlc/protocol/coordinator_census.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace dlc {
namespace {

using ::testing::HasSubstr;

TEST(CoordinatorCensusTest, NamesTwoSessionsOnceWhenBothKeepWriting) {
  CoordinatorCensus census("DLC_REPETITION");
  EXPECT_EQ(census.Hear(111, 7), "");
  EXPECT_EQ(census.Hear(111, 7), "");  // its heartbeat
  EXPECT_EQ(census.Hear(222, 8), "");  // perhaps the next run, the first one gone
  const std::string notice = census.Hear(111, 7);  // no: the first one is still writing
  EXPECT_THAT(notice, HasSubstr("two coordinators are writing DLC_REPETITION: session 111 and "
                                "session 222"));
  EXPECT_THAT(notice, HasSubstr("stop the coordinator that is not this run's"));
  EXPECT_EQ(census.Hear(222, 8), "") << "named once";
  EXPECT_EQ(census.Hear(111, 7), "");
}

TEST(CoordinatorCensusTest, NamesTwoWritersOfOneSessionByTheirKey) {
  CoordinatorCensus census("DLC_REPETITION");
  EXPECT_EQ(census.Hear(5, 1), "");
  EXPECT_EQ(census.Hear(5, 2), "");
  EXPECT_THAT(census.Hear(5, 1),
              HasSubstr("two writers with the coordinator's key are writing DLC_REPETITION in "
                        "session 5: a coordinator started twice with the same --session"));
}

TEST(CoordinatorCensusTest, ARestartedCoordinatorOrTheNextRunIsNoSecondCoordinator) {
  CoordinatorCensus census("DLC_REPETITION");
  for (int i = 0; i < 3; ++i) EXPECT_EQ(census.Hear(5, 1), "");
  for (int i = 0; i < 3; ++i) EXPECT_EQ(census.Hear(5, 2), "");  // restarted: new instance
  for (int i = 0; i < 3; ++i) EXPECT_EQ(census.Hear(9, 3), "");  // the next run
  // Unkeyed (instance 0): sessions alone.
  CoordinatorCensus unkeyed("DLC_REPETITION");
  EXPECT_EQ(unkeyed.Hear(5, 0), "");
  EXPECT_EQ(unkeyed.Hear(6, 0), "");
  EXPECT_THAT(unkeyed.Hear(5, 0), HasSubstr("session 5 and session 6"));
}

}  // namespace
}  // namespace dlc
