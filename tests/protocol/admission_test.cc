// Admission: each reason a message is not admitted is counted under its own name, and only it;
// a START fits only a run of the same p, mode and exactly the same T (one ulp off is refused),
// and the refusal's line names both sides.
#include "dlc/protocol/admission.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace dlc {
namespace {

const CoordinatorWatch::TimePoint t0{};

repetition_t Start(int64_t session, int rep, int steps, double sample_time, int8_t mode) {
  repetition_t message{};
  message.session = session;
  message.rep = rep;
  message.phase = repetition_t::START;
  message.steps = steps;
  message.sample_time = sample_time;
  message.mode = mode;
  return message;
}

// Only the counter named changed, by one.
void ExpectOnlyCounted(const IgnoredMessages& ignored, const int64_t IgnoredMessages::*counter) {
  EXPECT_EQ(ignored.total(), 1) << ignored.ToString();
  EXPECT_EQ(ignored.*counter, 1) << ignored.ToString();
}

TEST(AdmissionTest, ARunOfTheSameShapeFitsAndOneUlpOfTIsAnotherRun) {
  const RunShape ours{50, 0.02, ProtocolMode::kLockstep};
  EXPECT_TRUE(FitsRun(Start(5, 1, 50, 0.02, repetition_t::LOCKSTEP), ours));
  EXPECT_FALSE(FitsRun(Start(5, 1, 51, 0.02, repetition_t::LOCKSTEP), ours)) << "p";
  EXPECT_FALSE(FitsRun(Start(5, 1, 50, 0.02, repetition_t::REALTIME), ours)) << "mode";
  EXPECT_FALSE(FitsRun(Start(5, 1, 50, 0.02, repetition_t::BATCH), ours)) << "mode";
  const double up = std::nextafter(0.02, 1.0);
  const double down = std::nextafter(0.02, 0.0);
  EXPECT_FALSE(FitsRun(Start(5, 1, 50, up, repetition_t::LOCKSTEP), ours)) << "T one ulp up";
  EXPECT_FALSE(FitsRun(Start(5, 1, 50, down, repetition_t::LOCKSTEP), ours)) << "T one ulp down";
  EXPECT_FALSE(FitsRun(Start(5, 1, 50, std::numeric_limits<double>::quiet_NaN(),
                             repetition_t::LOCKSTEP),
                       ours));
  EXPECT_TRUE(FitsRun(Start(5, 1, 5, 0.2, repetition_t::BATCH),
                      RunShape{5, 0.2, ProtocolMode::kBatch}));
}

TEST(AdmissionTest, TheMismatchLineNamesBothSidesAndTheFix) {
  const RunShape ours{50, 0.02, ProtocolMode::kLockstep};
  EXPECT_EQ(RunMismatch(Start(5, 1, 60, 0.04, repetition_t::REALTIME), ours, "this plant"),
            "the coordinator runs p = 60 samples of T = 0.04 s in realtime mode, this plant p = 50 "
            "of T = 0.02 s in lockstep mode: give every process the files of one dlc split (or "
            "the same scenario and --set options)");
  // A mode no process knows is named by its number; a T one ulp off shows all its digits.
  const std::string odd = RunMismatch(Start(5, 1, 50, std::nextafter(0.02, 1.0), 7), ours,
                                      "this agent's configuration");
  EXPECT_NE(odd.find("T = 0.020000000000000004 s in mode 7 mode, this agent's configuration "
                     "p = 50 of T = 0.02 s in lockstep mode"),
            std::string::npos)
      << odd;
}

TEST(AdmissionTest, ARepetitionMessageOfAnotherSessionIsCountedOnce) {
  CoordinatorWatch watch("DLC_REPETITION", std::chrono::seconds(10), t0);
  IgnoredMessages ignored;
  repetition_t end = Start(5, 1, 50, 0.02, repetition_t::LOCKSTEP);
  end.phase = repetition_t::END;
  EXPECT_FALSE(AdmitRepetition(watch, end, /*may_open=*/false, t0, ignored));
  ExpectOnlyCounted(ignored, &IgnoredMessages::foreign_session);  // nothing bound yet

  ignored = {};
  EXPECT_TRUE(AdmitRepetition(watch, Start(5, 1, 50, 0.02, 0), true, t0, ignored));
  EXPECT_EQ(watch.session(), 5);
  EXPECT_EQ(ignored.total(), 0);
  EXPECT_FALSE(AdmitRepetition(watch, Start(6, 1, 50, 0.02, 0), true, t0, ignored));
  ExpectOnlyCounted(ignored, &IgnoredMessages::foreign_session);
}

TEST(AdmissionTest, AnotherMessageIsAdmittedOnlyInTheBoundSession) {
  CoordinatorWatch watch("DLC_REPETITION", std::chrono::seconds(10), t0);
  IgnoredMessages ignored;
  EXPECT_FALSE(AdmitSession(watch, 5, ignored)) << "no session bound yet";
  ExpectOnlyCounted(ignored, &IgnoredMessages::foreign_session);
  watch.Bind(5);
  ignored = {};
  EXPECT_TRUE(AdmitSession(watch, 5, ignored));
  EXPECT_EQ(ignored.total(), 0);
  EXPECT_FALSE(AdmitSession(watch, 4, ignored));
  ExpectOnlyCounted(ignored, &IgnoredMessages::foreign_session);

  // The coordinator's own session.
  ignored = {};
  EXPECT_TRUE(AdmitSession(int64_t{9}, int64_t{9}, ignored));
  EXPECT_EQ(ignored.total(), 0);
  EXPECT_FALSE(AdmitSession(int64_t{9}, int64_t{8}, ignored));
  ExpectOnlyCounted(ignored, &IgnoredMessages::foreign_session);
}

TEST(AdmissionTest, AnEarlierRepetitionIsStaleALaterOneOutOfRange) {
  IgnoredMessages ignored;
  EXPECT_TRUE(AdmitRep(3, 3, ignored));
  EXPECT_EQ(ignored.total(), 0);
  EXPECT_FALSE(AdmitRep(2, 3, ignored));
  ExpectOnlyCounted(ignored, &IgnoredMessages::stale);
  ignored = {};
  EXPECT_FALSE(AdmitRep(4, 3, ignored));
  ExpectOnlyCounted(ignored, &IgnoredMessages::out_of_range);

  // After the end of repetition 3, a copy of it is stale too; 4 has not started.
  ignored = {};
  CountAfterEnd(3, 3, ignored);
  ExpectOnlyCounted(ignored, &IgnoredMessages::stale);
  ignored = {};
  CountAfterEnd(4, 3, ignored);
  ExpectOnlyCounted(ignored, &IgnoredMessages::out_of_range);
}

}  // namespace
}  // namespace dlc
