// AgentEndpoint in protocol.mode realtime and batch, message by message: the table at every
// START until the history is in, per-sample answers without recording, the history learned
// from as applied (against a learner fed by hand), kept across a restart, a forged second
// history refused.
#include <chrono>
#include <cmath>
#include <map>
#include <string>
#include <memory>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "axis_agent/agent_endpoint.h"
#include "dlc/learning/agent_store.h"
#include "dlc/study/study.h"
#include "dlc/protocol/protocol_mode_wire.h"
#include "dlc/protocol/refusal.h"
#include "tests/support/recording_outboxes.h"
#include "tests/support/repetition_message.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

using std::chrono::seconds;

using RecordingOutbox = test::RecordingAgentOutbox;

constexpr int64_t kSession = 99;
constexpr int kAxis = 0;
// lcm-gen's constants have no out-of-line definition: copy them before gtest binds references.
constexpr int8_t kRefuse = axis_input_t::REFUSE;

class AgentModesTest : public ::testing::Test {
 protected:
  AgentModesTest() {
    scenario_ = LoadScenario(DLC_SOURCE_DIR "/scenarios/example1.yaml",
                             {"plant.coupling=5", "sample_time=0.2",
                              "axes.0.input_influence=0.099", "axes.1.input_influence=0.077"});
    p_ = scenario_.steps();
  }
  std::unique_ptr<AgentEndpoint> NewAgent(ProtocolMode mode, RecordingOutbox& outbox,
                                          const AgentStore* store = nullptr,
                                          int64_t pinned_session = 0) {
    mode_ = mode;
    AgentEndpoint::Options options;
    options.session = pinned_session;
    options.sample_time = scenario_.sample_time;
    options.protocol.mode = mode;
    return std::make_unique<AgentEndpoint>(MakeAxisLearner(scenario_, kAxis),
                                           OutputKind::kPosition, outbox, store, options, t0_);
  }
  repetition_t Repetition(int rep, int8_t phase, int64_t session = kSession) const {
    repetition_t m = test::RepetitionMessage(session, rep, p_, phase, scenario_.sample_time);
    m.mode = WireMode(mode_);
    return m;
  }
  // What the plant says happened: y(k) = 0.1 k + rep/100, u(1) held at u(0).
  axis_history_t History(int rep, const std::vector<double>& applied) const {
    axis_history_t h{};
    h.session = kSession;
    h.rep = rep;
    h.num_samples = p_ + 1;
    for (int k = 0; k <= p_; ++k) {
      h.position.push_back(0.1 * k + rep / 100.0);
      h.velocity.push_back(NAN);
    }
    h.num_inputs = p_;
    h.input = applied;
    h.held.assign(p_, 0);
    h.held[1] = 1;
    return h;
  }
  std::vector<double> AppliedOf(const AgentEndpoint& agent) const {
    std::vector<double> u;
    for (int k = 0; k < p_; ++k) u.push_back(agent.learner().Input(k));
    u[1] = u[0];  // held
    return u;
  }

  Scenario scenario_;
  int p_ = 0;
  ProtocolMode mode_ = ProtocolMode::kLockstep;
  AgentEndpoint::TimePoint t0_{};
  const test::FreshDir dir_{test::CurrentTestName()};
};

// Batch (docs/protocol.md §7.3): a table at START, again at every repeated START until the
// history is in, and the next one ahead, right after the report.
TEST_F(AgentModesTest, BatchSendsItsTableAheadWithTheReportAndAtEveryRepeatedStart) {
  RecordingOutbox outbox;
  auto agent = NewAgent(ProtocolMode::kBatch, outbox);
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  ASSERT_EQ(outbox.tables.size(), 2u);
  EXPECT_EQ(outbox.tables[0].rep, 1);
  ASSERT_EQ(outbox.tables[0].num_inputs, p_);
  for (int k = 0; k < p_; ++k) EXPECT_EQ(outbox.tables[0].input[k], agent->learner().Input(k));
  std::vector<double> table = outbox.tables[0].input;
  axis_history_t history = History(1, table);
  history.held.assign(p_, 0);
  agent->OnHistory(history, t0_);
  ASSERT_EQ(outbox.inputs.size(), 1u);
  EXPECT_EQ(outbox.inputs[0].step, p_) << "acknowledged";
  ASSERT_NE(agent->learner().Input(0), table[0]) << "it learned: its next table differs";
  // The next table goes ahead of START(2), right after the report.
  ASSERT_EQ(outbox.tables.size(), 3u);
  EXPECT_EQ(outbox.tables[2].rep, 2);
  for (int k = 0; k < p_; ++k) EXPECT_EQ(outbox.tables[2].input[k], agent->learner().Input(k));
  // A plant restarted before every agent had its history plays rep 1 again: the same table.
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  ASSERT_EQ(outbox.tables.size(), 4u);
  EXPECT_EQ(outbox.tables[3].rep, 1);
  EXPECT_EQ(outbox.tables[3].input, table);
  agent->OnHistory(history, t0_);
  EXPECT_EQ(agent->ignored().duplicate, 1) << "the replayed history is the one learned from";
  EXPECT_EQ(outbox.inputs.size(), 2u) << "and acknowledged again";
  // START(2): the plant holds the table sent ahead, so the first START is not answered; its
  // repetition (the coordinator's heartbeat: that table may have been lost) is.
  agent->OnRepetition(Repetition(2, repetition_t::START), t0_);
  EXPECT_EQ(outbox.tables.size(), 4u);
  agent->OnRepetition(Repetition(2, repetition_t::START), t0_);
  ASSERT_EQ(outbox.tables.size(), 5u);
  EXPECT_EQ(outbox.tables[4].rep, 2);
  EXPECT_EQ(outbox.tables[4].input, outbox.tables[2].input);
}

// Batch reports as soon as it has learned (its memory on disk), without waiting for END.
TEST_F(AgentModesTest, BatchReportsWhatItLearnedAtOnceAndAgainAtEnd) {
  RecordingOutbox outbox;
  const AgentStore store(dir_.string(), kAxis);
  auto agent = NewAgent(ProtocolMode::kBatch, outbox, &store);
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  ASSERT_EQ(outbox.tables.size(), 1u);
  EXPECT_TRUE(outbox.reports.empty()) << "nothing learned yet";
  agent->OnHistory(History(1, outbox.tables[0].input), t0_);
  ASSERT_EQ(outbox.inputs.size(), 1u);
  EXPECT_EQ(outbox.inputs[0].step, p_) << "the acknowledgement";
  ASSERT_EQ(outbox.reports.size(), 1u) << "the report beside it, before any END";
  EXPECT_EQ(outbox.reports[0].rep, 1);
  EXPECT_EQ(outbox.reports[0].input, outbox.tables[0].input);
  std::optional<AgentStore::Learned> saved = store.LoadLearned();
  ASSERT_TRUE(saved.has_value()) << "what is reported is on disk";
  EXPECT_EQ(saved->report.rep, 1);
  agent->OnRepetition(Repetition(1, repetition_t::END), t0_);
  ASSERT_EQ(outbox.reports.size(), 2u) << "END asks again (the coordinator lacks it)";
  EXPECT_EQ(outbox.reports[1].output, outbox.reports[0].output);
}

// A power cut after START(j + 1) went out may take j from the coordinator's journal (written,
// not yet synced) while the agents learned j + 1 (docs/protocol.md §5.4, §7.5): resumed, the
// coordinator runs j again. The agent answers it from the record before its newest one (the
// other memory slot) and then j + 1 from its newest, without refusing.
TEST_F(AgentModesTest, BatchAnswersTheRepetitionBeforeItsLastFromItsOlderRecord) {
  std::vector<std::vector<double>> tables;
  std::vector<axis_report_t> reports;
  {
    RecordingOutbox outbox;
    const AgentStore store(dir_.string(), kAxis);
    auto agent = NewAgent(ProtocolMode::kBatch, outbox, &store);
    for (int rep = 1; rep <= 2; ++rep) {
      agent->OnRepetition(Repetition(rep, repetition_t::START), t0_);
      tables.push_back(outbox.tables.back().input);
      agent->OnHistory(History(rep, tables.back()), t0_);
      reports.push_back(outbox.reports.back());
    }
    ASSERT_EQ(agent->learner().memory().completed_repetitions, 2);
  }
  // Started again from its memory (n = 3) under a coordinator resumed at 1.
  RecordingOutbox outbox;
  const AgentStore store(dir_.string(), kAxis);
  auto agent = NewAgent(ProtocolMode::kBatch, outbox, &store);
  auto now = t0_;
  for (int beat = 0; beat < 20; ++beat, now += std::chrono::milliseconds(50)) {
    agent->OnRepetition(Repetition(1, repetition_t::START), now);  // 1 s of heartbeats
  }
  EXPECT_EQ(agent->failure(), "") << "repetition 1 fits: its record is kept";
  ASSERT_FALSE(outbox.tables.empty());
  EXPECT_EQ(outbox.tables.back().rep, 1);
  EXPECT_EQ(outbox.tables.back().input, tables[0]) << "the table played the first time";
  agent->OnHistory(History(1, tables[0]), now);
  EXPECT_EQ(agent->ignored().duplicate, 1) << "the history learned from already";
  EXPECT_EQ(outbox.inputs.back().step, p_) << "acknowledged";
  agent->OnRepetition(Repetition(1, repetition_t::END), now);
  ASSERT_FALSE(outbox.reports.empty());
  EXPECT_EQ(outbox.reports.back().rep, 1);
  EXPECT_EQ(outbox.reports.back().output, reports[0].output);
  EXPECT_EQ(outbox.reports.back().input, reports[0].input);
  // Then 2 from its newest record, and 3 is its own next table.
  agent->OnRepetition(Repetition(2, repetition_t::START), now);
  EXPECT_EQ(outbox.tables.back().input, tables[1]);
  agent->OnRepetition(Repetition(2, repetition_t::END), now);
  EXPECT_EQ(outbox.reports.back().rep, 2);
  EXPECT_EQ(outbox.reports.back().output, reports[1].output);
  agent->OnRepetition(Repetition(3, repetition_t::START), now);
  EXPECT_EQ(outbox.tables.back().rep, 3);
  EXPECT_EQ(agent->learner().memory().completed_repetitions, 2);
  EXPECT_EQ(agent->failure(), "");
}

// A memory written in another session is another run's, however much it learned: exactly 1
// (START(1) = n - 1, a repetition replayed) and exactly 2 (START(1) = n - 2, the power cut's
// case) fit a fresh run by their count, and used to be taken. Refused at once naming the folder
// and both sessions, the peers told which session, and nothing in the folder touched; the same
// memory heard in its own session is answered.
TEST_F(AgentModesTest, BatchRefusesAMemoryOfAnotherSessionWhateverItLearned) {
  constexpr int64_t kOther = kSession + 1;
  for (int learned = 1; learned <= 2; ++learned) {
    const test::FreshDir dir(test::CurrentTestName() + "_" + std::to_string(learned));
    const AgentStore store(dir.string(), kAxis);
    {
      RecordingOutbox outbox;
      auto agent = NewAgent(ProtocolMode::kBatch, outbox, &store);
      for (int rep = 1; rep <= learned; ++rep) {
        agent->OnRepetition(Repetition(rep, repetition_t::START), t0_);
        agent->OnHistory(History(rep, outbox.tables.back().input), t0_);
      }
      ASSERT_EQ(agent->learner().memory().completed_repetitions, learned);
    }
    const std::map<std::string, std::string> before = test::FolderBytes(dir.path());

    RecordingOutbox outbox;
    auto agent = NewAgent(ProtocolMode::kBatch, outbox, &store);
    agent->OnRepetition(Repetition(1, repetition_t::START, kOther), t0_);
    EXPECT_EQ(agent->failure(),
              "axis_agent 0: the run is session " + std::to_string(kOther) +
                  " but this agent's memory " + dir.string() + " was written in session " +
                  std::to_string(kSession) + " (" + std::to_string(learned) + " repetition" +
                  (learned == 1 ? "" : "s") + " learned): it is another run's memory; give a "
                  "fresh --memory folder (or delete " + dir.string() + "), or continue that "
                  "run (dlc launch --resume, or every process with --session " +
                  std::to_string(kSession) + ")")
        << learned;
    EXPECT_TRUE(outbox.tables.empty()) << "nothing of the run answered";
    ASSERT_EQ(outbox.reports.size(), static_cast<std::size_t>(kRefusalCopies));
    ASSERT_EQ(outbox.inputs.size(), static_cast<std::size_t>(kRefusalCopies));
    for (const axis_report_t& report : outbox.reports) {
      EXPECT_TRUE(IsRefusal(report));
      EXPECT_EQ(report.session, kOther) << "to the run it hears";
      EXPECT_EQ(report.rep, learned);
      EXPECT_EQ(RefusedMemorySession(report), kSession) << "the memory's session, for its line";
    }
    for (const axis_input_t& input : outbox.inputs) {
      EXPECT_EQ(input.restart, kRefuse);
      EXPECT_EQ(input.session, kOther);
    }
    EXPECT_EQ(test::FolderBytes(dir.path()), before) << "nothing lost or overwritten";

    // The same memory in its own session: repetition 1 is answered, not refused.
    RecordingOutbox own_outbox;
    auto own = NewAgent(ProtocolMode::kBatch, own_outbox, &store);
    own->OnRepetition(Repetition(1, repetition_t::START), t0_);
    own->OnRepetition(Repetition(1, repetition_t::START), t0_ + std::chrono::seconds(1));
    EXPECT_EQ(own->failure(), "") << learned;
    ASSERT_FALSE(own_outbox.tables.empty()) << learned;
    EXPECT_EQ(own_outbox.tables.back().rep, 1);
  }
}

// Given the run's session up front (--session, as dlc launch gives it), the agent knows at
// start that its memory is another run's: it refuses before any message, to the session given,
// and keeps refusing (not finished) for a coordinator started after it
// (AgentEndpointTest.AnAgentRefusingAtStartIsHeardByACoordinatorStartedAfterIt).
TEST_F(AgentModesTest, AnAgentGivenTheSessionRefusesAnotherRunsMemoryAtStart) {
  const AgentStore store(dir_.string(), kAxis);
  {
    RecordingOutbox outbox;
    auto agent = NewAgent(ProtocolMode::kBatch, outbox, &store);
    agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
    agent->OnHistory(History(1, outbox.tables.back().input), t0_);
  }
  RecordingOutbox outbox;
  auto agent = NewAgent(ProtocolMode::kBatch, outbox, &store, kSession + 7);
  EXPECT_EQ(agent->stage(), AgentEndpoint::Stage::kRefusing);
  EXPECT_FALSE(agent->finished());
  EXPECT_NE(agent->failure().find("the run is session " + std::to_string(kSession + 7) +
                                  " but this agent's memory " + dir_.string() +
                                  " was written in session " + std::to_string(kSession)),
            std::string::npos)
      << agent->failure();
  ASSERT_EQ(outbox.reports.size(), static_cast<std::size_t>(kRefusalCopies));
  EXPECT_EQ(outbox.reports.front().session, kSession + 7);
  EXPECT_EQ(RefusedMemorySession(outbox.reports.front()), kSession);

  RecordingOutbox own_outbox;
  auto own = NewAgent(ProtocolMode::kBatch, own_outbox, &store, kSession);
  EXPECT_FALSE(own->finished()) << own->failure();
  EXPECT_TRUE(own_outbox.reports.empty());
}

TEST_F(AgentModesTest, RealtimeAnswersARepetitionPlayedAgainWithTheInputAppliedTheFirstTime) {
  RecordingOutbox outbox;
  auto agent = NewAgent(ProtocolMode::kRealtime, outbox);
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  const std::vector<double> applied = AppliedOf(*agent);  // u(1) held at u(0)
  agent->OnHistory(History(1, applied), t0_);
  ASSERT_EQ(outbox.inputs.size(), 1u);
  // A restarted plant plays rep 1 again: each output gets the input applied in rep 1, not the
  // learned input of rep 2.
  for (int k = 0; k < p_; ++k) {
    axis_output_t y{};
    y.session = kSession;
    y.rep = 1;
    y.step = k;
    y.position = 0.1 * k;
    agent->OnOutput(y, t0_);
    ASSERT_EQ(outbox.inputs.size(), static_cast<size_t>(k) + 2);
    EXPECT_EQ(outbox.inputs.back().rep, 1);
    EXPECT_EQ(outbox.inputs.back().u, applied[k]) << k;
    EXPECT_NE(outbox.inputs.back().u, agent->learner().Input(k)) << k;
  }
  EXPECT_EQ(agent->learner().memory().completed_repetitions, 1) << "nothing learned again";
}

TEST_F(AgentModesTest, RealtimeAnswersEachOutputAndLearnsFromTheAppliedHistory) {
  RecordingOutbox outbox;
  auto agent = NewAgent(ProtocolMode::kRealtime, outbox);
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  axis_output_t y{};
  y.session = kSession;
  y.rep = 1;
  y.step = 2;  // outputs 0 and 1 never came: still answered, no restart
  y.position = 0.3;
  agent->OnOutput(y, t0_);
  ASSERT_EQ(outbox.inputs.size(), 1u);
  EXPECT_EQ(outbox.inputs[0].step, 2);
  EXPECT_EQ(outbox.inputs[0].restart, 0);
  EXPECT_EQ(outbox.inputs[0].u, agent->learner().Input(2));

  const std::vector<double> applied = AppliedOf(*agent);
  // The truth: a learner given the history's outputs and the applied input by hand.
  AxisLearner truth = MakeAxisLearner(scenario_, kAxis);
  const axis_history_t history = History(1, applied);
  for (int k = 0; k <= p_; ++k) truth.RecordOutput(k, history.position[k]);
  truth.RecordAppliedInput(Eigen::Map<const Eigen::VectorXd>(applied.data(), p_));
  const AxisRepetitionReport want = truth.FinishRepetition();

  agent->OnHistory(history, t0_);
  agent->OnRepetition(Repetition(1, repetition_t::END), t0_);
  ASSERT_EQ(outbox.reports.size(), 1u);
  const axis_report_t& got = outbox.reports[0];
  EXPECT_EQ(got.max_abs_error, want.max_abs_error);
  EXPECT_EQ(got.input, applied) << "the report holds what was applied";
  EXPECT_EQ(got.held, history.held);
  for (int k = 0; k < p_; ++k) EXPECT_EQ(agent->learner().Input(k), truth.Input(k)) << k;
}

TEST_F(AgentModesTest, AHistoryIsKeptAcrossARestartAndASecondOneIsRefused) {
  const AgentStore store(dir_.string(), kAxis);
  std::vector<double> applied;
  {
    RecordingOutbox outbox;
    auto agent = NewAgent(ProtocolMode::kRealtime, outbox, &store);
    agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
    applied = AppliedOf(*agent);
    agent->OnHistory(History(1, applied), t0_);
    axis_history_t forged = History(1, applied);
    forged.position[3] += 1.0;
    agent->OnHistory(forged, t0_);
    EXPECT_EQ(agent->ignored().conflicting, 1);
    EXPECT_EQ(outbox.inputs.size(), 2u) << "acknowledged again either way";
  }  // killed after its ack, before END
  RecordingOutbox outbox;
  auto restarted = NewAgent(ProtocolMode::kRealtime, outbox, &store);
  restarted->OnRepetition(Repetition(1, repetition_t::END), t0_);
  ASSERT_EQ(outbox.reports.size(), 1u);
  EXPECT_EQ(outbox.reports[0].input, applied) << "the applied input came back from disk";
  EXPECT_EQ(outbox.reports[0].output[3], History(1, applied).position[3]) << "not the forgery";
  EXPECT_EQ(outbox.reports[0].held, History(1, applied).held);
}

TEST_F(AgentModesTest, AHistoryOfAnotherSizeOrWithANonFiniteNumberChangesNothing) {
  RecordingOutbox outbox;
  auto agent = NewAgent(ProtocolMode::kBatch, outbox);
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  axis_history_t short_history = History(1, AppliedOf(*agent));
  short_history.input.pop_back();
  short_history.held.pop_back();
  short_history.num_inputs = p_ - 1;
  agent->OnHistory(short_history, t0_);
  axis_history_t nan = History(1, AppliedOf(*agent));
  nan.input[2] = NAN;
  agent->OnHistory(nan, t0_);
  axis_history_t flags = History(1, AppliedOf(*agent));
  flags.held[0] = 7;
  agent->OnHistory(flags, t0_);
  EXPECT_EQ(agent->ignored().out_of_range, 1);
  EXPECT_EQ(agent->ignored().rejected, 2);
  EXPECT_TRUE(outbox.inputs.empty());
  EXPECT_FALSE(agent->learner().has_all_outputs());
}

TEST_F(AgentModesTest, ARunOfAnotherModeEndsTheAgentNamingBoth) {
  RecordingOutbox outbox;
  // Of the run's session (pinned): a wrong setup. Before any session it would be a stranger's.
  auto agent = NewAgent(ProtocolMode::kRealtime, outbox, nullptr, kSession);
  repetition_t start = Repetition(1, repetition_t::START);
  start.mode = repetition_t::BATCH;
  agent->OnRepetition(start, t0_);
  EXPECT_NE(agent->failure().find("in batch mode, this agent's configuration p = 5 of T = 0.2 s in "
                                  "realtime mode"),
            std::string::npos)
      << agent->failure();
}

}  // namespace
}  // namespace dlc
