// PlantEndpoint, driven message by message with an in-memory outbox. The truth it is compared
// with is the same kind of plant stepped directly with the same inputs.
#include "plant_server/plant_endpoint.h"

#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/scenario/scenario.h"
#include "dlc/plants/plant.h"
#include "dlc/protocol/refusal.h"
#include "tests/support/failing_plant.h"
#include "tests/support/recording_outboxes.h"
#include "tests/support/repetition_message.h"

namespace dlc {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

using RecordingOutbox = test::RecordingPlantOutbox;

constexpr int64_t kSession = 0x1234567890abcdefLL;
// lcm-gen's constants have no out-of-line definition: copy them before gtest binds references.
constexpr int8_t kRunning = plant_status_t::RUNNING;
constexpr int8_t kDone = plant_status_t::DONE;
constexpr int8_t kIdle = plant_status_t::IDLE;
constexpr int8_t kRefused = plant_status_t::REFUSED;
constexpr int8_t kFailed = plant_status_t::FAILED;

Scenario Example1() {
  return LoadScenario(DLC_SOURCE_DIR "/scenarios/example1.yaml", {"plant.coupling=5"});
}

class PlantEndpointTest : public ::testing::Test {
 protected:
  PlantEndpointTest()
      : scenario_(Example1()),
        p_(scenario_.steps()),
        endpoint_(MakePlant(scenario_), outbox_, Options(), t0_) {}

  static PlantEndpoint::Options Options() {
    PlantEndpoint::Options options;
    options.retransmit_interval = milliseconds(20);
    options.peer_timeout = seconds(10);
    return options;
  }
  repetition_t Repetition(int rep, int8_t phase, int64_t session = kSession) const {
    return test::RepetitionMessage(session, rep, p_, phase, scenario_.sample_time);
  }
  static axis_input_t Input(int rep, int step, double u, int64_t session = kSession,
                            bool restart = false) {
    axis_input_t m{};
    m.session = session;
    m.rep = rep;
    m.step = step;
    m.u = u;
    m.restart = restart ? 1 : 0;
    return m;
  }
  axis_input_t Bound(int axis, const axis_input_t& input) const {
    return test::Answering(outbox_, axis, input);
  }
  /// The last output published for `axis`.
  const axis_output_t& LastOutput(int axis) const {
    for (auto it = outbox_.outputs.rbegin(); it != outbox_.outputs.rend(); ++it) {
      if (it->first == axis) return it->second;
    }
    throw std::logic_error("no output");
  }
  static double U(int axis, int k) { return 0.1 * (axis + 1) * (k + 1); }

  Scenario scenario_;
  int p_;
  RecordingOutbox outbox_;
  PlantEndpoint::TimePoint t0_{};
  PlantEndpoint endpoint_;
};

TEST_F(PlantEndpointTest, RunsARepetitionInLockStepLikeThePlantItself) {
  std::unique_ptr<Plant> truth = MakePlant(scenario_);
  truth->Reset();
  endpoint_.OnRepetition(Repetition(1, repetition_t::START), t0_);
  ASSERT_EQ(endpoint_.state(), kRunning);
  ASSERT_EQ(outbox_.statuses.back().state, kRunning);
  for (int k = 0; k <= p_; ++k) {
    const std::vector<JointMeasurement> y = truth->Measure();
    for (int i = 0; i < 2; ++i) {
      const axis_output_t& out = LastOutput(i);
      EXPECT_EQ(out.session, kSession);
      EXPECT_EQ(out.rep, 1);
      ASSERT_EQ(out.step, k);
      EXPECT_EQ(out.position, y[i].position);  // bit for bit
    }
    endpoint_.OnInput(0, Bound(0, Input(1, k, U(0, k))), t0_);
    EXPECT_EQ(endpoint_.step(), k) << "stepped before every axis answered";
    endpoint_.OnInput(1, Bound(1, Input(1, k, U(1, k))), t0_);
    if (k < p_) truth->Step(Eigen::Vector2d(U(0, k), U(1, k)));
  }
  EXPECT_EQ(endpoint_.state(), kDone);
  EXPECT_EQ(outbox_.statuses.back().state, kDone);
  EXPECT_EQ(outbox_.outputs.size(), 2u * (p_ + 1));
  EXPECT_EQ(endpoint_.ignored().total(), 0);
}

TEST_F(PlantEndpointTest, AnInputThatAnswersNoOutputOfOursIsNeverApplied) {
  std::unique_ptr<Plant> truth = MakePlant(scenario_);
  truth->Reset();
  endpoint_.OnRepetition(Repetition(1, repetition_t::START), t0_);
  const std::int64_t nonce0 = LastOutput(0).nonce;
  ASSERT_NE(nonce0, 0);
  ASSERT_NE(LastOutput(1).nonce, nonce0);  // each output its own
  axis_input_t blind = Input(1, 0, 99.0);  // answers nothing
  endpoint_.OnInput(0, blind, t0_);
  blind.answers = nonce0 + 1;  // a guess
  endpoint_.OnInput(0, blind, t0_);
  EXPECT_EQ(endpoint_.ignored().unbound, 2);
  // The rogue's input for the next step, sent right after the genuine one of this step and so
  // before output 1 existed: it can only carry a nonce it has seen.
  axis_input_t early = Input(1, 1, 99.0);
  early.answers = nonce0;
  endpoint_.OnInput(0, Bound(0, Input(1, 0, 1.5)), t0_);
  endpoint_.OnInput(1, Bound(1, Input(1, 0, 2.5)), t0_);
  ASSERT_EQ(endpoint_.step(), 1);
  endpoint_.OnInput(0, early, t0_);  // arrives once the plant is at step 1: still refused
  EXPECT_EQ(endpoint_.ignored().unbound, 3);
  endpoint_.OnInput(0, Bound(0, Input(1, 1, -0.5)), t0_);
  endpoint_.OnInput(1, Bound(1, Input(1, 1, 0.5)), t0_);
  ASSERT_EQ(endpoint_.step(), 2);
  truth->Step(Eigen::Vector2d(1.5, 2.5));
  truth->Step(Eigen::Vector2d(-0.5, 0.5));
  EXPECT_EQ(LastOutput(0).position, truth->Measure()[0].position);
  EXPECT_EQ(LastOutput(1).position, truth->Measure()[1].position);
  // A retransmission is the same output, with the same nonce.
  const std::int64_t nonce2 = LastOutput(0).nonce;
  endpoint_.OnTimer(t0_ + milliseconds(25));
  EXPECT_EQ(LastOutput(0).nonce, nonce2);
  EXPECT_EQ(endpoint_.ignored().total(), 3);
}

TEST_F(PlantEndpointTest, DuplicateInputIsIgnoredNotAppliedTwice) {
  std::unique_ptr<Plant> truth = MakePlant(scenario_);
  truth->Reset();
  endpoint_.OnRepetition(Repetition(1, repetition_t::START), t0_);
  endpoint_.OnInput(0, Bound(0, Input(1, 0, 1.5)), t0_);
  endpoint_.OnInput(0, Bound(0, Input(1, 0, -7.0)), t0_);  // a duplicate must not replace the input
  endpoint_.OnInput(1, Bound(1, Input(1, 0, 2.5)), t0_);
  endpoint_.OnInput(1, Bound(1, Input(1, 0, 2.5)), t0_);   // late duplicate of a step already taken
  truth->Step(Eigen::Vector2d(1.5, 2.5));
  EXPECT_EQ(endpoint_.step(), 1);
  EXPECT_EQ(LastOutput(0).position, truth->Measure()[0].position);
  EXPECT_EQ(LastOutput(1).position, truth->Measure()[1].position);
  EXPECT_EQ(endpoint_.ignored().duplicate, 1);
  EXPECT_EQ(endpoint_.ignored().stale, 1);
}

TEST_F(PlantEndpointTest, ForeignSessionIsIgnoredAndCounted) {
  endpoint_.OnRepetition(Repetition(1, repetition_t::START), t0_);
  const size_t sent = outbox_.outputs.size();
  endpoint_.OnInput(0, Bound(0, Input(1, 0, 1.0, kSession + 1)), t0_);
  endpoint_.OnInput(1, Bound(1, Input(1, 0, 1.0, kSession + 1)), t0_);
  endpoint_.OnRepetition(Repetition(1, repetition_t::STOP, kSession + 1), t0_);
  EXPECT_EQ(endpoint_.step(), 0);
  EXPECT_FALSE(endpoint_.stopped());
  EXPECT_EQ(outbox_.outputs.size(), sent);
  EXPECT_EQ(endpoint_.ignored().foreign_session, 3);
  endpoint_.OnRepetition(Repetition(1, repetition_t::STOP), t0_);
  EXPECT_TRUE(endpoint_.stopped());
}

TEST_F(PlantEndpointTest, WithoutAPinnedSessionTheFirstStartOpensTheRun) {
  // The default (processes started by hand): whoever's START comes first is adopted.
  endpoint_.OnRepetition(Repetition(1, repetition_t::START, kSession + 1), t0_);
  EXPECT_EQ(endpoint_.session(), kSession + 1);
}

TEST_F(PlantEndpointTest, APinnedSessionIgnoresAForeignStartHeardFirst) {
  PlantEndpoint::Options options = Options();
  options.session = kSession;
  RecordingOutbox outbox;
  PlantEndpoint pinned(MakePlant(scenario_), outbox, options, t0_);
  pinned.OnRepetition(Repetition(1, repetition_t::START, kSession + 1), t0_);  // a rogue first
  EXPECT_TRUE(outbox.outputs.empty()) << "a foreign START must not reset or run the plant";
  EXPECT_EQ(pinned.ignored().foreign_session, 1);
  pinned.OnRepetition(Repetition(1, repetition_t::START), t0_);
  EXPECT_EQ(pinned.session(), kSession);
  ASSERT_EQ(outbox.outputs.size(), 2u);  // step 0 of rep 1, one output per axis
  EXPECT_EQ(outbox.outputs.front().second.session, kSession);
}

TEST_F(PlantEndpointTest, StaleAndOutOfRangeMessagesChangeNothing) {
  endpoint_.OnRepetition(Repetition(1, repetition_t::START), t0_);
  for (int k = 0; k <= p_; ++k) {
    endpoint_.OnInput(0, Bound(0, Input(1, k, 0.0)), t0_);
    endpoint_.OnInput(1, Bound(1, Input(1, k, 0.0)), t0_);
  }
  ASSERT_EQ(endpoint_.state(), kDone);
  endpoint_.OnRepetition(Repetition(2, repetition_t::START), t0_);
  ASSERT_EQ(endpoint_.rep(), 2);
  endpoint_.OnInput(0, Bound(0, Input(1, 0, 9.0)), t0_);   // rep 1 is over: stale
  endpoint_.OnInput(0, Bound(0, Input(3, 0, 9.0)), t0_);   // rep 3 not begun: out of range
  endpoint_.OnInput(0, Bound(0, Input(2, 5, 9.0)), t0_);   // step 5 not reached: out of range
  endpoint_.OnInput(7, Bound(7, Input(2, 0, 9.0)), t0_);   // no axis 7
  endpoint_.OnRepetition(Repetition(1, repetition_t::START), t0_);  // stale START
  EXPECT_EQ(endpoint_.step(), 0);
  EXPECT_EQ(endpoint_.ignored().stale, 2);
  EXPECT_EQ(endpoint_.ignored().out_of_range, 3);
}

TEST_F(PlantEndpointTest, RepeatedStartIsAnsweredWithStatusNotAReset) {
  endpoint_.OnRepetition(Repetition(1, repetition_t::START), t0_);
  endpoint_.OnInput(0, Bound(0, Input(1, 0, 1.0)), t0_);
  endpoint_.OnInput(1, Bound(1, Input(1, 0, 1.0)), t0_);
  const size_t statuses = outbox_.statuses.size();
  endpoint_.OnRepetition(Repetition(1, repetition_t::START), t0_);
  EXPECT_EQ(endpoint_.step(), 1);
  ASSERT_EQ(outbox_.statuses.size(), statuses + 1);
  EXPECT_EQ(outbox_.statuses.back().state, kRunning);
  EXPECT_EQ(outbox_.statuses.back().step, 1);
  EXPECT_EQ(endpoint_.ignored().duplicate, 1);
}

TEST_F(PlantEndpointTest, RetransmitsOnlyTheLateAxisOutputOnTheTimer) {
  endpoint_.OnRepetition(Repetition(1, repetition_t::START), t0_);
  endpoint_.OnInput(0, Bound(0, Input(1, 0, 1.0)), t0_);
  const size_t sent = outbox_.outputs.size();
  EXPECT_EQ(endpoint_.next_deadline(), t0_ + milliseconds(20));
  endpoint_.OnTimer(t0_ + milliseconds(19));
  EXPECT_EQ(outbox_.outputs.size(), sent) << "retransmitted before the interval";
  endpoint_.OnTimer(t0_ + milliseconds(20));
  ASSERT_EQ(outbox_.outputs.size(), sent + 1);
  EXPECT_EQ(outbox_.outputs.back().first, 1);
  EXPECT_EQ(outbox_.outputs.back().second.step, 0);
  EXPECT_EQ(endpoint_.retransmissions(), 1);
  EXPECT_EQ(endpoint_.next_deadline(), t0_ + milliseconds(40));
}

TEST_F(PlantEndpointTest, RestartRequestRunsTheRepetitionAgainFromStepZero) {
  endpoint_.OnRepetition(Repetition(1, repetition_t::START), t0_);
  const double y0 = LastOutput(0).position;
  for (int k = 0; k < 3; ++k) {
    endpoint_.OnInput(0, Bound(0, Input(1, k, U(0, k))), t0_);
    endpoint_.OnInput(1, Bound(1, Input(1, k, U(1, k))), t0_);
  }
  const double y3 = LastOutput(0).position;
  endpoint_.OnInput(1, Bound(1, Input(1, 2, 0.0, kSession, true)), t0_);  // stale: step 2 is past
  EXPECT_EQ(endpoint_.step(), 3);
  endpoint_.OnInput(1, Bound(1, Input(1, 3, 0.0, kSession, true)), t0_);
  EXPECT_EQ(endpoint_.step(), 0);
  EXPECT_EQ(endpoint_.restarts(), 1);
  EXPECT_EQ(LastOutput(0).step, 0);
  EXPECT_EQ(LastOutput(1).step, 0);
  EXPECT_EQ(LastOutput(0).position, y0);
  for (int k = 0; k < 3; ++k) {
    endpoint_.OnInput(0, Bound(0, Input(1, k, U(0, k))), t0_);
    endpoint_.OnInput(1, Bound(1, Input(1, k, U(1, k))), t0_);
  }
  EXPECT_EQ(LastOutput(0).position, y3) << "the re-run must reproduce the same samples";
}

TEST_F(PlantEndpointTest, ANonFiniteInputIsRejectedAndIsNoSignOfTheAgent) {
  endpoint_.OnRepetition(Repetition(1, repetition_t::START), t0_);
  endpoint_.OnInput(0, Bound(0, Input(1, 0, U(0, 0))), t0_ + seconds(5));
  endpoint_.OnInput(1, Bound(1, Input(1, 0, NAN)), t0_ + seconds(5));
  endpoint_.OnInput(1, Bound(1, Input(1, 0, INFINITY)), t0_ + seconds(6));
  endpoint_.OnInput(1, Bound(1, Input(1, 0, NAN, kSession, /*restart=*/true)), t0_ + seconds(7));
  EXPECT_EQ(endpoint_.step(), 0);
  EXPECT_EQ(endpoint_.restarts(), 0);
  EXPECT_EQ(endpoint_.ignored().rejected, 3);
  EXPECT_EQ(endpoint_.next_deadline(), t0_ + milliseconds(20)) << "retransmission";
  // Axis 1 was last heard at the START: it times out at t0 + 10 s, the NaNs notwithstanding.
  endpoint_.OnRepetition(Repetition(1, repetition_t::START), t0_ + seconds(9));  // heartbeat
  endpoint_.OnTimer(t0_ + seconds(10));
  EXPECT_NE(endpoint_.failure().find("AXIS1_INPUT"), std::string::npos) << endpoint_.failure();
}

TEST_F(PlantEndpointTest, RestartsAreCountedAndBoundedPerRepetition) {
  EXPECT_EQ(PlantEndpoint::Options().max_restarts_per_repetition, 100);
  PlantEndpoint::Options options = Options();
  options.max_restarts_per_repetition = 20;
  PlantEndpoint endpoint(MakePlant(scenario_), outbox_, options, t0_);
  endpoint.OnRepetition(Repetition(1, repetition_t::START), t0_);
  for (int i = 1; i <= 20; ++i) {
    endpoint.OnInput(1, Bound(1, Input(1, 0, 0.0, kSession, true)), t0_);
    ASSERT_TRUE(endpoint.failure().empty()) << i << ": " << endpoint.failure();
  }
  EXPECT_EQ(endpoint.restarts(), 20);
  EXPECT_EQ(endpoint.restarts_this_repetition(), 20);
  EXPECT_EQ(outbox_.statuses.back().restarts, 20);  // on PLANT_STATUS
  // The bound is per repetition: rep 2 may be restarted 20 times again.
  for (int k = 0; k <= p_; ++k) {
    endpoint.OnInput(0, Bound(0, Input(1, k, U(0, k))), t0_);
    endpoint.OnInput(1, Bound(1, Input(1, k, U(1, k))), t0_);
  }
  ASSERT_EQ(endpoint.state(), kDone);
  endpoint.OnRepetition(Repetition(2, repetition_t::START), t0_);
  EXPECT_EQ(endpoint.restarts_this_repetition(), 0);
  for (int i = 1; i <= 19; ++i) endpoint.OnInput(0, Bound(0, Input(2, 0, 0.0, kSession, true)), t0_);
  endpoint.OnInput(1, Bound(1, Input(2, 0, 0.0, kSession, true)), t0_);
  EXPECT_TRUE(endpoint.failure().empty());
  // One more: the plant gives up, naming the axis that kept asking (not the last one).
  endpoint.OnInput(1, Bound(1, Input(2, 0, 0.0, kSession, true)), t0_);
  EXPECT_NE(endpoint.failure().find("restarted 21 times (more than 20), 19 of them asked on "
                                     "AXIS0_INPUT"),
            std::string::npos)
      << endpoint.failure();
  EXPECT_NE(endpoint.failure().find("axis_agent --axis 0"), std::string::npos);
  EXPECT_EQ(endpoint.failure().find('\n'), std::string::npos) << "one line";
  EXPECT_EQ(endpoint.restarts(), 41);
  EXPECT_NE(endpoint.Summary().find("repetitions restarted 41 (most in one repetition 21)"),
            std::string::npos)
      << endpoint.Summary();
}

TEST_F(PlantEndpointTest, SilentPeersEndItWithAnErrorNamingTheChannel) {
  EXPECT_EQ(endpoint_.next_deadline(), t0_ + seconds(10));
  endpoint_.OnTimer(t0_ + seconds(10));
  EXPECT_NE(endpoint_.failure().find("DLC_REPETITION"), std::string::npos) << endpoint_.failure();

  RecordingOutbox outbox;
  PlantEndpoint waiting(MakePlant(scenario_), outbox, Options(), t0_);
  waiting.OnRepetition(Repetition(1, repetition_t::START), t0_);
  waiting.OnInput(0, test::Answering(outbox, 0, Input(1, 0, 1.0)), t0_ + seconds(5));
  waiting.OnRepetition(Repetition(1, repetition_t::START), t0_ + seconds(9));  // heartbeat
  waiting.OnTimer(t0_ + seconds(10));
  EXPECT_NE(waiting.failure().find("AXIS1_INPUT"), std::string::npos) << waiting.failure();
}

TEST_F(PlantEndpointTest, AStartOfAnotherSampleTimeIsRefusedInOurSessionAndIgnoredBeforeIt) {
  // Before the session is known, a START of another T may be anybody's: ignored, not obeyed.
  repetition_t other = Repetition(1, repetition_t::START);
  other.sample_time = scenario_.sample_time * 2;
  endpoint_.OnRepetition(other, t0_);
  EXPECT_EQ(endpoint_.state(), kIdle);
  EXPECT_TRUE(endpoint_.failure().empty());
  EXPECT_EQ(endpoint_.ignored().out_of_range, 1);
  // ... and if nothing else comes, the timeout says what was heard.
  endpoint_.OnTimer(t0_ + seconds(10));
  EXPECT_NE(endpoint_.failure().find("T = 0.04 s in lockstep mode, this plant p = 50 of T = 0.02 s"),
            std::string::npos)
      << endpoint_.failure();

  // With the run's session given up front, the same START is a wrong setup: one clear line.
  PlantEndpoint::Options pinned = Options();
  pinned.session = kSession;
  PlantEndpoint strict(MakePlant(scenario_), outbox_, pinned, t0_);
  strict.OnRepetition(other, t0_);
  EXPECT_NE(strict.failure().find("the coordinator runs p = 50 samples of T = 0.04 s"),
            std::string::npos)
      << strict.failure();
  EXPECT_NE(strict.failure().find("dlc split"), std::string::npos);
  EXPECT_EQ(strict.state(), kIdle);
}

TEST_F(PlantEndpointTest, StartsOfAnotherSplitAloneAreRefusedWithinASecond) {
  // issue 16: the plant explained the mismatch only after its 10 s timeout. A START of another
  // mode heard once may be a stray copy; heard for kUnfitStartGrace with nothing else, it is
  // the run's coordinator with another split's file.
  repetition_t other = Repetition(1, repetition_t::START);
  other.mode = repetition_t::REALTIME;
  endpoint_.OnRepetition(other, t0_);
  EXPECT_TRUE(endpoint_.failure().empty());
  endpoint_.OnRepetition(other, t0_ + milliseconds(250));
  EXPECT_TRUE(endpoint_.failure().empty());
  EXPECT_TRUE(outbox_.statuses.empty());
  endpoint_.OnRepetition(other, t0_ + milliseconds(500));
  EXPECT_EQ(endpoint_.failure(),
            "plant_server: the coordinator runs p = 50 samples of T = 0.02 s in realtime mode, "
            "this plant p = 50 of T = 0.02 s in lockstep mode: give every process the files of "
            "one dlc split (or the same scenario and --set options)");
  // ... and says so to that START's coordinator, which ends the run at once.
  ASSERT_EQ(outbox_.statuses.size(), static_cast<std::size_t>(kRefusalCopies));
  EXPECT_EQ(outbox_.statuses.back().state, kRefused);
  EXPECT_EQ(outbox_.statuses.back().session, kSession);
  EXPECT_EQ(outbox_.statuses.back().rep, 1);
}

TEST_F(PlantEndpointTest, AStartOfAnotherSplitInOurSessionIsRefusedToTheCoordinator) {
  PlantEndpoint::Options pinned = Options();
  pinned.session = kSession;
  PlantEndpoint strict(MakePlant(scenario_), outbox_, pinned, t0_);
  repetition_t other = Repetition(1, repetition_t::START);
  other.steps = p_ * 2;
  strict.OnRepetition(other, t0_);
  EXPECT_NE(strict.failure().find("the coordinator runs p = 100"), std::string::npos);
  ASSERT_FALSE(outbox_.statuses.empty());
  EXPECT_EQ(outbox_.statuses.back().state, kRefused);
}

TEST_F(PlantEndpointTest, AnAgentsRefusalEndsThePlantAtOnceNamingTheAgent) {
  endpoint_.OnRepetition(Repetition(1, repetition_t::START), t0_);
  ASSERT_EQ(endpoint_.state(), kRunning);
  axis_input_t refusal = RefusalInput(kSession + 1, 1);
  endpoint_.OnInput(1, refusal, t0_ + milliseconds(500));
  EXPECT_TRUE(endpoint_.failure().empty()) << "another session's refusal is not ours";
  refusal.session = kSession;
  endpoint_.OnInput(1, refusal, t0_ + milliseconds(550));  // answers no output: still heard
  EXPECT_NE(endpoint_.failure().find("plant_server: axis_agent 1 refused the run on AXIS1_INPUT "
                                     "and quit"),
            std::string::npos)
      << endpoint_.failure();
}

TEST_F(PlantEndpointTest, TheCoordinatorsAbortEndsThePlantAtOnce) {
  endpoint_.OnRepetition(Repetition(1, repetition_t::START), t0_);
  endpoint_.OnRepetition(Repetition(1, repetition_t::ABORT), t0_ + milliseconds(60));
  EXPECT_EQ(endpoint_.failure(),
            "plant_server: " + DescribeAbort(1));
  EXPECT_FALSE(endpoint_.stopped());
}

TEST_F(PlantEndpointTest, AStepThePlantCannotTakeEndsItNamingWhereAndTellsTheCoordinator) {
  constexpr int kFailAt = 3;
  PlantEndpoint failing(std::make_unique<test::FailingPlant>(MakePlant(scenario_), kFailAt), outbox_,
                        Options(), t0_);
  failing.OnRepetition(Repetition(1, repetition_t::START), t0_);
  for (int k = 0; k < kFailAt; ++k) {
    for (int i = 0; i < 2; ++i) failing.OnInput(i, Bound(i, Input(1, k, U(i, k))), t0_);
  }
  ASSERT_TRUE(failing.failure().empty()) << failing.failure();
  ASSERT_EQ(failing.step(), kFailAt);
  const std::size_t outputs_before = outbox_.outputs.size();
  const std::size_t statuses_before = outbox_.statuses.size();
  for (int i = 0; i < 2; ++i) {
    failing.OnInput(i, Bound(i, Input(1, kFailAt, U(i, kFailAt))), t0_);
  }
  EXPECT_EQ(failing.failure(),
            "plant_server: repetition 1, sample 3: joint q2 went unstable");
  EXPECT_TRUE(failing.finished());
  EXPECT_EQ(outbox_.outputs.size(), outputs_before) << "no output after the failed step";
  ASSERT_EQ(outbox_.statuses.size(), statuses_before + kRefusalCopies);
  for (std::size_t s = statuses_before; s < outbox_.statuses.size(); ++s) {
    EXPECT_EQ(outbox_.statuses[s].state, kFailed);
    EXPECT_EQ(outbox_.statuses[s].session, kSession);
    EXPECT_EQ(outbox_.statuses[s].rep, 1);
    EXPECT_EQ(outbox_.statuses[s].step, kFailAt);
  }
  // Finished: nothing more is sent, whatever comes.
  failing.OnTimer(t0_ + seconds(1));
  failing.OnRepetition(Repetition(1, repetition_t::START), t0_ + seconds(1));
  EXPECT_EQ(outbox_.statuses.size(), statuses_before + kRefusalCopies);
  EXPECT_EQ(outbox_.outputs.size(), outputs_before);
}

}  // namespace
}  // namespace dlc
