// protocol.mode realtime and batch, the whole protocol over the in-memory network (virtual
// time, so the plant's clock is exact and a run takes milliseconds):
//  - batch equals the in-process study bit for bit under loss, duplication, reordering and
//    agents killed anywhere, played at once (time_scale 0) or on the clock;
//  - realtime with round trips well inside the period misses nothing and equals it too;
//  - realtime with round trips around the period misses inputs: each one is held (the previous
//    applied input), counted by the plant, reported by the agent, recorded by the
//    coordinator, and learned from as applied (checked against an independent replay).
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "dlc/learning/learning_law.h"
#include "dlc/common/tracking_error.h"
#include "tests/support/network_run.h"

namespace dlc {
namespace {

using std::chrono::microseconds;
using std::chrono::milliseconds;
using test::ExpectSameRecord;
using test::Latency;
using test::PlantCounts;
using test::RunOverNetwork;

Scenario Example2(int repetitions, std::vector<std::string> overrides) {
  overrides.insert(overrides.begin(),
                   {"repetitions=" + std::to_string(repetitions), "plots.repetitions=[1]"});
  Scenario s = LoadScenario(DLC_SOURCE_DIR "/scenarios/example2.yaml", overrides);
  ResolveInputInfluences(s, *MakePlant(s));
  return s;
}

int TotalMisses(const RunRecord& record) {
  int misses = 0;
  for (const auto& reports : record.repetitions) {
    for (const AxisRepetitionReport& r : reports) misses += r.misses();
  }
  return misses;
}

TEST(BatchProtocolTest, PlayedAtOnceUnderLossDuplicationAndReorderingItEqualsTheStudy) {
  const Scenario scenario = test::Example1Study(8, {"protocol.mode=batch", "protocol.time_scale=0"});
  const RunRecord truth = RunInProcessStudy(scenario);
  for (unsigned seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    PlantCounts plant;
    const RunRecord got = RunOverNetwork(scenario, 0.2, 0.2, seed, 0.0, nullptr, {}, &plant);
    ExpectSameRecord(got, truth);
    EXPECT_EQ(TotalMisses(got), 0);
    EXPECT_EQ(plant.misses, 0);
    EXPECT_EQ(plant.steps_timed, 0u) << "time_scale 0 has no clock";
  }
}

TEST(BatchProtocolTest, AnAgentKilledAnywhereOnTheClockGivesTheSameResult) {
  // On the clock (T x 0.1 per step) there is time to be killed while the table plays.
  const Scenario scenario =
      test::Example1Study(8, {"protocol.mode=batch", "protocol.time_scale=0.1"});
  const RunRecord truth = RunInProcessStudy(scenario);
  int kills = 0;
  for (unsigned seed : {11u, 12u, 13u}) {
    SCOPED_TRACE(seed);
    PlantCounts plant;
    ExpectSameRecord(RunOverNetwork(scenario, 0.05, 0.05, seed, 0.05, &kills, {}, &plant), truth);
    EXPECT_EQ(plant.steps_timed, 8u * static_cast<unsigned>(scenario.steps()))
        << "every step of every repetition played on the clock, once";
  }
  EXPECT_GT(kills, 10) << "too few restarts to mean anything";
}

// A killed plant keeps nothing; the coordinator's repeated START makes a new one collect the
// tables and play the repetition again. An agent that learned from the history the dead plant
// sent (killed while it waited for the other acknowledgements) sends its table again from the
// input its saved report says was applied, and acknowledges the same history again.
TEST(BatchProtocolTest, ThePlantKilledAnywhereOnTheClockGivesTheSameResult) {
  const Scenario scenario =
      test::Example1Study(8, {"protocol.mode=batch", "protocol.time_scale=0.1"});
  const int kills =
      test::ExpectSameRecordUnderKills(scenario, {41u, 42u, 43u}, 0.03, test::Victim::kPlant);
  EXPECT_GT(kills, 10) << "too few restarts to mean anything";
}

TEST(BatchProtocolTest, TheCoordinatorKilledAnywhereGivesTheSameResult) {
  const Scenario scenario =
      test::Example1Study(8, {"protocol.mode=batch", "protocol.time_scale=0.1"});
  const int kills = test::ExpectSameRecordUnderKills(scenario, {51u, 52u, 53u}, 0.02,
                                                     test::Victim::kCoordinator);
  EXPECT_GT(kills, 10) << "too few restarts to mean anything";
}

TEST(BatchProtocolTest, TheNonlinearRobotUnderLossEqualsTheStudy) {
  const Scenario scenario = Example2(4, {"protocol.mode=batch", "protocol.time_scale=0"});
  ExpectSameRecord(RunOverNetwork(scenario, 0.2, 0.2, 7, 0.02), RunInProcessStudy(scenario));
}

TEST(RealtimeProtocolTest, RoundTripsWellInsideThePeriodMissNothingAndEqualTheStudy) {
  // T = 20 ms at time_scale 1; one-way latency 10 us..3 ms: every input is in by its deadline.
  const Scenario scenario = test::Example1Study(8, {"protocol.mode=realtime"});
  PlantCounts plant;
  const RunRecord got = RunOverNetwork(scenario, 0.0, 0.2, 5, 0.0, nullptr, {}, &plant);
  ExpectSameRecord(got, RunInProcessStudy(scenario));
  EXPECT_EQ(plant.misses, 0);
  EXPECT_EQ(TotalMisses(got), 0);
  EXPECT_EQ(plant.steps_timed, 8u * static_cast<unsigned>(scenario.steps()));
}

// An independent replay of what the agents should have learned from a realtime run: axis i's
// input of repetition j+1 is the input applied in j plus L e^j (the learning law alone, no
// protocol), and rep 1 starts from the scenario's initial input.
void ExpectLearnedFromTheAppliedInput(const Scenario& scenario, const RunRecord& record) {
  for (int axis = 0; axis < scenario.num_axes(); ++axis) {
    const AxisLearner fresh = MakeAxisLearner(scenario, axis);
    const LearningLaw law = MakeLearningLaw(scenario, axis);
    Eigen::VectorXd intended = fresh.memory().input;  // u^1
    for (size_t j = 0; j < record.repetitions.size(); ++j) {
      const AxisRepetitionReport& r = record.repetitions[j][axis];
      ASSERT_EQ(r.input.size(), scenario.steps());
      // The applied input is the intended one except where it was held.
      for (int k = 0; k < scenario.steps(); ++k) {
        const bool held = !r.held.empty() && r.held[k] == 1;
        if (held) {
          ASSERT_GT(k, 0) << "u(0) is never missed: the clock starts with it";
          EXPECT_EQ(r.input(k), r.input(k - 1)) << "rep " << j + 1 << " k " << k;
        } else {
          EXPECT_EQ(r.input(k), intended(k)) << "rep " << j + 1 << " k " << k;
        }
      }
      intended = r.input + law.Correction(TrackingError(r.desired, r.output));
    }
  }
}

TEST(RealtimeProtocolTest, RoundTripsAroundThePeriodAreHeldCountedAndLearnedFromAsApplied) {
  // One-way 5..15 ms: the round trip (10..30 ms) misses the 20 ms deadline about half the time.
  const Scenario scenario = test::Example1Study(6, {"protocol.mode=realtime"});
  PlantCounts plant;
  const RunRecord got = RunOverNetwork(scenario, 0.0, 0.0, 9, 0.0, nullptr,
                                       Latency{microseconds(5000), microseconds(15000)}, &plant);
  ASSERT_EQ(got.repetitions.size(), 6u);
  const int samples = 6 * scenario.num_axes() * scenario.steps();
  EXPECT_GT(plant.misses, samples / 10);
  EXPECT_LT(plant.misses, samples - samples / 10);
  EXPECT_EQ(TotalMisses(got), plant.misses) << "the coordinator records the plant's count";
  ExpectLearnedFromTheAppliedInput(scenario, got);
  // Held inputs change what happens: the errors are not the study's.
  const RunRecord ideal = RunInProcessStudy(scenario);
  EXPECT_NE(got.repetitions.back()[0].max_abs_error, ideal.repetitions.back()[0].max_abs_error);
}

TEST(RealtimeProtocolTest, LostOutputsAreMissesNotRetransmissionsAndTheRunStillEnds) {
  const Scenario scenario = test::Example1Study(5, {"protocol.mode=realtime"});
  PlantCounts plant;
  const RunRecord got = RunOverNetwork(scenario, 0.1, 0.0, 21, 0.0, nullptr, {}, &plant);
  ASSERT_EQ(got.repetitions.size(), 5u);
  EXPECT_GT(plant.misses, 0);
  EXPECT_EQ(TotalMisses(got), plant.misses);
  ExpectLearnedFromTheAppliedInput(scenario, got);
}

TEST(RealtimeProtocolTest, AnAgentKilledMidRepetitionIsHeldAndTheRunGoesOn) {
  const Scenario scenario = test::Example1Study(6, {"protocol.mode=realtime"});
  int kills = 0;
  PlantCounts plant;
  const RunRecord got = RunOverNetwork(scenario, 0.0, 0.0, 31, 0.01, &kills, {}, &plant);
  ASSERT_EQ(got.repetitions.size(), 6u);
  EXPECT_GT(kills, 0);
  EXPECT_GT(plant.misses, 0) << "a dead agent's inputs are held";
  ExpectLearnedFromTheAppliedInput(scenario, got);
}

// What realtime guarantees across a killed plant or coordinator: the run completes, every
// recorded repetition is one the plant really applied (held inputs counted, each agent learning
// from what was applied), and with round trips well inside the period (no miss) the results
// are the study's, as without the kill.
TEST(RealtimeProtocolTest, ThePlantOrTheCoordinatorKilledMidRunGivesTheStudyWhenNothingMisses) {
  const Scenario scenario = test::Example1Study(6, {"protocol.mode=realtime"});
  const RunRecord truth = RunInProcessStudy(scenario);
  for (test::Victim victim : {test::Victim::kPlant, test::Victim::kCoordinator}) {
    SCOPED_TRACE(victim == test::Victim::kPlant ? "plant" : "coordinator");
    int kills = 0;
    const RunRecord got =
        RunOverNetwork(scenario, 0.0, 0.0, 61, 0.005, &kills, {}, nullptr, victim);
    EXPECT_GT(kills, 3) << "too few restarts to mean anything";
    EXPECT_EQ(TotalMisses(got), 0);
    ExpectSameRecord(got, truth);
    ExpectLearnedFromTheAppliedInput(scenario, got);
  }
}

}  // namespace
}  // namespace dlc
