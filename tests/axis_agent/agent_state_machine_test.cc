// AgentEndpoint's state machine (docs/architecture.md#the-agents-state-machine): the table of
// its transitions against the one drawn there, and the transitions that decide whether the
// plant is due (so whether its silence ends the agent), in each protocol mode, message by
// message in virtual time. Also what a mode does with a message of another mode.
#include <chrono>
#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <memory>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "axis_agent/agent_endpoint.h"
#include "dlc/learning/axis_learner.h"
#include "dlc/protocol/protocol_mode_wire.h"
#include "dlc/scenario/scenario.h"
#include "tests/support/recording_outboxes.h"
#include "tests/support/repetition_message.h"

namespace dlc {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
using Stage = AgentEndpoint::Stage;
using Event = AgentEndpoint::Event;

constexpr int64_t kSession = 4242;
constexpr int kAxis = 0;

TEST(AgentStageTableTest, IsTheOneDrawnInTheArchitecture) {
  // Every pair not listed leaves the stage as it is.
  const std::map<std::pair<Stage, Event>, Stage> drawn = {
      {{Stage::kAwaitingSession, Event::kCoordinatorHeard}, Stage::kAwaitingStart},
      {{Stage::kAwaitingStart, Event::kStartOfNext}, Stage::kRunning},
      {{Stage::kRunning, Event::kStartOfOther}, Stage::kAwaitingStart},
      {{Stage::kRunning, Event::kEnd}, Stage::kAwaitingStart},
      {{Stage::kRunning, Event::kLearned}, Stage::kAwaitingStart},
      {{Stage::kAwaitingSession, Event::kStop}, Stage::kStopped},
      {{Stage::kAwaitingStart, Event::kStop}, Stage::kStopped},
      {{Stage::kRunning, Event::kStop}, Stage::kStopped},
      {{Stage::kAwaitingSession, Event::kFailure}, Stage::kFailed},
      {{Stage::kAwaitingStart, Event::kFailure}, Stage::kFailed},
      {{Stage::kRunning, Event::kFailure}, Stage::kFailed},
      // Refused before the coordinator was heard: refusing until it is, or until its timeout.
      {{Stage::kAwaitingSession, Event::kRefusal}, Stage::kRefusing},
      {{Stage::kAwaitingStart, Event::kRefusal}, Stage::kFailed},
      {{Stage::kRunning, Event::kRefusal}, Stage::kFailed},
      {{Stage::kRefusing, Event::kCoordinatorHeard}, Stage::kFailed},
      {{Stage::kRefusing, Event::kFailure}, Stage::kFailed},
  };
  const Stage stages[] = {Stage::kAwaitingSession, Stage::kAwaitingStart, Stage::kRunning,
                          Stage::kRefusing,        Stage::kStopped,       Stage::kFailed};
  const Event events[] = {Event::kCoordinatorHeard, Event::kStartOfNext, Event::kStartOfOther,
                          Event::kEnd,     Event::kLearned,       Event::kStop,
                          Event::kRefusal, Event::kFailure};
  for (Stage stage : stages) {
    for (Event event : events) {
      const auto it = drawn.find({stage, event});
      EXPECT_EQ(AgentEndpoint::After(stage, event), it == drawn.end() ? stage : it->second)
          << "stage " << static_cast<int>(stage) << ", event " << static_cast<int>(event);
    }
  }
}

class AgentStateMachineTest : public ::testing::Test {
 protected:
  AgentStateMachineTest()
      : scenario_(LoadScenario(DLC_SOURCE_DIR "/scenarios/example1.yaml",
                               {"sample_time=0.2", "axes.0.input_influence=0.099",
                                "axes.1.input_influence=0.077"})),
        p_(scenario_.steps()) {}

  std::unique_ptr<AgentEndpoint> NewAgent(ProtocolMode mode) {
    mode_ = mode;
    AgentEndpoint::Options options;
    options.peer_timeout = seconds(10);
    options.sample_time = scenario_.sample_time;
    options.protocol.mode = mode;
    return std::make_unique<AgentEndpoint>(MakeAxisLearner(scenario_, kAxis),
                                           OutputKind::kPosition, outbox_, nullptr, options, t0_);
  }
  repetition_t Repetition(int rep, int8_t phase) const {
    repetition_t m = test::RepetitionMessage(kSession, rep, p_, phase, scenario_.sample_time);
    m.mode = WireMode(mode_);
    return m;
  }
  static axis_output_t Output(int rep, int k) {
    axis_output_t m{};
    m.session = kSession;
    m.rep = rep;
    m.step = k;
    m.position = 0.01 * k + rep;
    m.velocity = NAN;
    m.nonce = 100 * rep + k + 1;
    return m;
  }
  axis_history_t History(int rep, const AgentEndpoint& agent) const {
    axis_history_t h{};
    h.session = kSession;
    h.rep = rep;
    h.num_samples = p_ + 1;
    h.num_inputs = p_;
    for (int k = 0; k <= p_; ++k) {
      h.position.push_back(0.1 * k + rep);
      h.velocity.push_back(NAN);
    }
    for (int k = 0; k < p_; ++k) h.input.push_back(agent.learner().Input(k));
    h.held.assign(p_, 0);
    h.nonce = 7 * rep;
    return h;
  }
  AgentEndpoint::TimePoint At(double s) const {
    return t0_ + std::chrono::duration_cast<AgentEndpoint::Duration>(
                     std::chrono::duration<double>(s));
  }

  Scenario scenario_;
  int p_;
  ProtocolMode mode_ = ProtocolMode::kLockstep;
  test::RecordingAgentOutbox outbox_;
  AgentEndpoint::TimePoint t0_{};
};

TEST_F(AgentStateMachineTest, TheSessionIsAdoptedFromTheFirstStartAndStopEndsIt) {
  auto agent = NewAgent(ProtocolMode::kLockstep);
  EXPECT_EQ(agent->stage(), Stage::kAwaitingSession);
  agent->OnOutput(Output(1, 0), t0_);
  EXPECT_EQ(agent->ignored().foreign_session, 1) << "no session yet: nobody's output";
  EXPECT_TRUE(outbox_.inputs.empty());
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  EXPECT_EQ(agent->stage(), Stage::kRunning);
  EXPECT_EQ(agent->session(), kSession);
  agent->OnRepetition(Repetition(1, repetition_t::STOP), t0_);
  EXPECT_EQ(agent->stage(), Stage::kStopped);
  EXPECT_TRUE(agent->stopped());
  EXPECT_TRUE(agent->failure().empty());
  const int64_t ignored = agent->ignored().total();
  agent->OnOutput(Output(1, 0), t0_);
  agent->OnRepetition(Repetition(1, repetition_t::ABORT), t0_);
  agent->OnTimer(At(100));
  EXPECT_EQ(agent->stage(), Stage::kStopped) << "a stopped agent hears nothing more";
  EXPECT_EQ(agent->ignored().total(), ignored);
  EXPECT_TRUE(outbox_.inputs.empty());
}

TEST_F(AgentStateMachineTest, ACoordinatorNeverHeardEndsItFromAwaitingTheSession) {
  auto agent = NewAgent(ProtocolMode::kLockstep);
  agent->OnTimer(At(9.9));
  EXPECT_EQ(agent->stage(), Stage::kAwaitingSession);
  EXPECT_EQ(agent->next_deadline(), At(10));
  agent->OnTimer(At(10));
  EXPECT_EQ(agent->stage(), Stage::kFailed);
  EXPECT_NE(agent->failure().find("no START on DLC_REPETITION"), std::string::npos)
      << agent->failure();
}

// Lock-step: the plant is due only while the coordinator runs n. A START of another repetition
// (a delayed copy, a resumed coordinator) leaves RUNNING, the next START(n) enters it again and
// starts the plant's timer afresh; a repeated START(n) does not.
TEST_F(AgentStateMachineTest, ThePlantIsDueOnlyWhileTheCoordinatorRunsN) {
  auto agent = NewAgent(ProtocolMode::kLockstep);
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  for (int k = 0; k <= p_; ++k) agent->OnOutput(Output(1, k), t0_);
  agent->OnRepetition(Repetition(1, repetition_t::END), t0_);
  EXPECT_EQ(agent->stage(), Stage::kAwaitingStart) << "END: n = 2 not started yet";
  ASSERT_EQ(agent->learner().next_repetition(), 2);
  ASSERT_EQ(outbox_.reports.size(), 1u);

  agent->OnRepetition(Repetition(2, repetition_t::START), At(1));
  EXPECT_EQ(agent->stage(), Stage::kRunning);
  EXPECT_EQ(agent->next_deadline(), At(11)) << "the plant's silence, before the coordinator's";
  agent->OnRepetition(Repetition(1, repetition_t::START), At(5));
  EXPECT_EQ(agent->stage(), Stage::kAwaitingStart) << "the coordinator runs 1 (n - 1)";
  EXPECT_EQ(agent->next_deadline(), At(15)) << "only the coordinator's silence counts";
  agent->OnTimer(At(11));
  EXPECT_FALSE(agent->finished()) << "the plant is not due while 1 is run";

  agent->OnRepetition(Repetition(2, repetition_t::START), At(12));
  EXPECT_EQ(agent->stage(), Stage::kRunning);
  agent->OnRepetition(Repetition(2, repetition_t::START), At(20));  // a heartbeat
  EXPECT_EQ(agent->next_deadline(), At(22)) << "a repeated START(n) does not restart it";
  agent->OnTimer(At(21.9));
  EXPECT_FALSE(agent->finished());
  agent->OnTimer(At(22));
  EXPECT_EQ(agent->stage(), Stage::kFailed);
  EXPECT_EQ(agent->failure(), "axis_agent 0: no message on AXIS0_OUTPUT for rep 2 within 10 s: "
                              "is plant_server running?");
}

// Realtime and batch: the history learns at once, so n moves on while the coordinator still
// repeats START of the repetition played until the plant's DONE: the plant is no longer due.
TEST_F(AgentStateMachineTest, AHistoryLearnedLeavesRunningInBothPlayedModes) {
  for (ProtocolMode mode : {ProtocolMode::kRealtime, ProtocolMode::kBatch}) {
    SCOPED_TRACE(ToString(mode));
    outbox_ = {};
    auto agent = NewAgent(mode);
    agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
    EXPECT_EQ(agent->stage(), Stage::kRunning);
    agent->OnHistory(History(1, *agent), At(1));
    EXPECT_EQ(agent->stage(), Stage::kAwaitingStart);
    EXPECT_EQ(agent->learner().next_repetition(), 2);
    ASSERT_EQ(outbox_.inputs.size(), 1u);
    EXPECT_EQ(outbox_.inputs[0].step, p_) << "the history is acknowledged";
    // Realtime reports at END; batch at once too, beside the acknowledgement (§7.4).
    const std::size_t at_once = mode == ProtocolMode::kBatch ? 1 : 0;
    EXPECT_EQ(outbox_.reports.size(), at_once);
    for (double s : {5.0, 10.0, 15.0, 20.0}) {
      agent->OnRepetition(Repetition(1, repetition_t::START), At(s));
      agent->OnTimer(At(s));
    }
    EXPECT_FALSE(agent->finished()) << agent->failure();
    EXPECT_EQ(agent->stage(), Stage::kAwaitingStart);
    agent->OnRepetition(Repetition(1, repetition_t::END), At(21));
    ASSERT_EQ(outbox_.reports.size(), at_once + 1);
    EXPECT_EQ(outbox_.reports.back().rep, 1);
    agent->OnRepetition(Repetition(2, repetition_t::START), At(22));
    EXPECT_EQ(agent->stage(), Stage::kRunning);
  }
}

// Batch: the plant may be silent for the peer timeout plus its playing, p T time_scale, and
// its silence names the history channel; realtime names both channels, at the peer timeout.
TEST_F(AgentStateMachineTest, ThePlantsTimeoutAndChannelAreTheModes) {
  const double playing = p_ * scenario_.sample_time;  // time_scale 1
  for (const auto& [mode, due, channel] :
       std::vector<std::tuple<ProtocolMode, double, std::string>>{
           {ProtocolMode::kBatch, 10 + playing, "AXIS0_HISTORY"},
           {ProtocolMode::kRealtime, 10, "AXIS0_OUTPUT or AXIS0_HISTORY"}}) {
    SCOPED_TRACE(ToString(mode));
    auto agent = NewAgent(mode);
    agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
    agent->OnRepetition(Repetition(1, repetition_t::START), At(due - 1));  // a heartbeat
    EXPECT_EQ(agent->next_deadline(), At(due));
    agent->OnTimer(At(due) - milliseconds(1));
    EXPECT_FALSE(agent->finished());
    agent->OnTimer(At(due));
    EXPECT_EQ(agent->stage(), Stage::kFailed);
    EXPECT_NE(agent->failure().find("no message on " + channel + " for rep 1 within"),
              std::string::npos)
        << agent->failure();
  }
}

TEST_F(AgentStateMachineTest, AMessageOfAnotherModeIsOutOfRangeAndUnanswered) {
  auto lockstep = NewAgent(ProtocolMode::kLockstep);
  lockstep->OnRepetition(Repetition(1, repetition_t::START), t0_);
  lockstep->OnHistory(History(1, *lockstep), t0_);
  EXPECT_EQ(lockstep->ignored().out_of_range, 1);
  EXPECT_EQ(lockstep->learner().next_repetition(), 1) << "nothing learned from it";
  EXPECT_TRUE(outbox_.inputs.empty());

  auto batch = NewAgent(ProtocolMode::kBatch);
  batch->OnRepetition(Repetition(1, repetition_t::START), t0_);
  batch->OnOutput(Output(1, 0), t0_);
  EXPECT_EQ(batch->ignored().out_of_range, 1);
  EXPECT_TRUE(outbox_.inputs.empty());
  EXPECT_EQ(outbox_.tables.size(), 1u) << "the table of START(1) only";

  auto realtime = NewAgent(ProtocolMode::kRealtime);
  realtime->OnRepetition(Repetition(1, repetition_t::START), t0_);
  realtime->OnOutput(Output(1, p_), t0_);
  EXPECT_TRUE(outbox_.inputs.empty()) << "y(p) asks for no input: the history is acked";
  realtime->OnRepetition(Repetition(1, repetition_t::END), t0_);
  EXPECT_EQ(realtime->ignored().out_of_range, 1) << "END(n) before its history cannot be";
  EXPECT_TRUE(outbox_.reports.empty());
}

TEST_F(AgentStateMachineTest, AbortFailsItFromAnyLiveStage) {
  auto unbound = NewAgent(ProtocolMode::kLockstep);
  unbound->OnRepetition(Repetition(1, repetition_t::ABORT), t0_);
  EXPECT_EQ(unbound->stage(), Stage::kAwaitingSession) << "an ABORT cannot open a session";
  unbound->OnRepetition(Repetition(1, repetition_t::END), t0_);
  EXPECT_EQ(unbound->stage(), Stage::kAwaitingStart) << "an END opens it";
  unbound->OnRepetition(Repetition(1, repetition_t::ABORT), t0_);
  EXPECT_EQ(unbound->stage(), Stage::kFailed);
  EXPECT_FALSE(unbound->failure().empty());
}

}  // namespace
}  // namespace dlc
