// AgentEndpoint, driven message by message with an in-memory outbox. Its truth is an
// AxisLearner fed the same outputs directly, as the in-process study does.
#include "axis_agent/agent_endpoint.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/learning/axis_learner.h"
#include "dlc/scenario/scenario.h"
#include "dlc/protocol/refusal.h"
#include "tests/support/recording_outboxes.h"
#include "tests/support/repetition_message.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

using RecordingOutbox = test::RecordingAgentOutbox;

constexpr int64_t kSession = 0x0ddba11cafef00dLL;
constexpr int kAxis = 1;
// lcm-gen's constants have no out-of-line definition: copy them before gtest binds references.
constexpr int8_t kRefuse = axis_input_t::REFUSE;

Scenario Example1() {
  return LoadScenario(DLC_SOURCE_DIR "/scenarios/example1.yaml",
                      {"plant.coupling=5", "axes.0.input_influence=0.099",
                       "axes.1.input_influence=0.077"});
}

/// A deterministic stand-in for the plant's measurement of rep j at step k.
double Measured(int rep, int k) { return std::sin(0.3 * k + rep) * 0.01 * rep + 0.02 * k; }

class AgentEndpointTest : public ::testing::Test {
 protected:
  AgentEndpointTest() : scenario_(Example1()), p_(scenario_.steps()) {}

  std::unique_ptr<AgentEndpoint> NewAgent(RecordingOutbox& outbox, const AgentStore* store,
                                          int64_t pinned_session = 0) {
    AgentEndpoint::Options options;
    options.peer_timeout = seconds(10);
    options.session = pinned_session;
    options.sample_time = scenario_.sample_time;
    return std::make_unique<AgentEndpoint>(MakeAxisLearner(scenario_, kAxis),
                                           OutputKind::kPosition, outbox, store, options, t0_);
  }
  repetition_t Repetition(int rep, int8_t phase, int64_t session = kSession) const {
    return test::RepetitionMessage(session, rep, p_, phase, scenario_.sample_time);
  }
  static axis_output_t Output(int rep, int k, int64_t session = kSession) {
    axis_output_t m{};
    m.session = session;
    m.rep = rep;
    m.step = k;
    m.position = Measured(rep, k);
    m.velocity = NAN;
    m.nonce = 1000 * rep + k + 1;  // as the plant's: distinct per output
    return m;
  }
  /// Runs repetitions 1..n through `agent` as the coordinator and plant would.
  void LearnRepetitions(AgentEndpoint& agent, int n) const {
    for (int rep = 1; rep <= n; ++rep) {
      agent.OnRepetition(Repetition(rep, repetition_t::START), t0_);
      Feed(agent, rep, 0, p_);
      agent.OnRepetition(Repetition(rep, repetition_t::END), t0_);
    }
  }
  /// Feeds rep's outputs k = from..to, one message each.
  static void Feed(AgentEndpoint& agent, int rep, int from, int to) {
    for (int k = from; k <= to; ++k) agent.OnOutput(Output(rep, k), PlantTime());
  }
  static AgentEndpoint::TimePoint PlantTime() { return AgentEndpoint::TimePoint{}; }
  /// The reports an uninterrupted learner gives for reps 1..n.
  std::vector<AxisRepetitionReport> Truth(int n) const {
    AxisLearner learner = MakeAxisLearner(scenario_, kAxis);
    std::vector<AxisRepetitionReport> reports;
    for (int j = 1; j <= n; ++j) {
      for (int k = 0; k <= p_; ++k) learner.RecordOutput(k, Measured(j, k));
      reports.push_back(learner.FinishRepetition());
    }
    return reports;
  }
  static void ExpectSame(const axis_report_t& got, const AxisRepetitionReport& want) {
    EXPECT_EQ(got.rep, want.rep);
    EXPECT_EQ(got.axis, want.axis);
    EXPECT_EQ(got.max_abs_error, want.max_abs_error);
    EXPECT_EQ(got.rms_error, want.rms_error);
    ASSERT_EQ(got.num_inputs, want.input.size());
    for (int k = 0; k < got.num_inputs; ++k) EXPECT_EQ(got.input[k], want.input(k)) << k;
    ASSERT_EQ(got.num_samples, want.output.size());
    for (int k = 0; k < got.num_samples; ++k) EXPECT_EQ(got.output[k], want.output(k)) << k;
  }

  Scenario scenario_;
  int p_;
  const test::FreshDir dir_{test::CurrentTestName()};
  AgentEndpoint::TimePoint t0_{};
};

TEST_F(AgentEndpointTest, AnswersEachOutputWithItsInputAndReportsWhatTheLearnerLearns) {
  RecordingOutbox outbox;
  auto agent = NewAgent(outbox, nullptr);
  const AxisLearner fresh = MakeAxisLearner(scenario_, kAxis);
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  Feed(*agent, 1, 0, p_);
  ASSERT_EQ(outbox.inputs.size(), static_cast<size_t>(p_ + 1));
  for (int k = 0; k < p_; ++k) {
    EXPECT_EQ(outbox.inputs[k].session, kSession);
    EXPECT_EQ(outbox.inputs[k].rep, 1);
    EXPECT_EQ(outbox.inputs[k].step, k);
    EXPECT_EQ(outbox.inputs[k].u, fresh.Input(k));
    EXPECT_EQ(outbox.inputs[k].restart, 0);
    EXPECT_EQ(outbox.inputs[k].answers, Output(1, k).nonce);  // bound to what it answers
  }
  EXPECT_EQ(outbox.inputs[p_].step, p_);  // the ack
  EXPECT_EQ(outbox.inputs[p_].answers, Output(1, p_).nonce);
  agent->OnRepetition(Repetition(1, repetition_t::END), t0_);
  ASSERT_EQ(outbox.reports.size(), 1u);
  const std::vector<AxisRepetitionReport> truth = Truth(2);
  ExpectSame(outbox.reports[0], truth[0]);
  // Rep 2 uses the learned input.
  Feed(*agent, 2, 0, 0);
  EXPECT_EQ(outbox.inputs.back().u, truth[1].input(0));
}

TEST_F(AgentEndpointTest, DuplicatesAreAnsweredAgainNeverLearnedTwice) {
  RecordingOutbox outbox;
  auto agent = NewAgent(outbox, nullptr);
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  Feed(*agent, 1, 0, 3);
  Feed(*agent, 1, 3, 3);
  ASSERT_EQ(outbox.inputs.size(), 5u);
  EXPECT_EQ(outbox.inputs[4].step, 3);
  EXPECT_EQ(outbox.inputs[4].u, outbox.inputs[3].u);
  Feed(*agent, 1, 4, p_);
  agent->OnRepetition(Repetition(1, repetition_t::END), t0_);
  agent->OnRepetition(Repetition(1, repetition_t::END), t0_);
  ASSERT_EQ(outbox.reports.size(), 2u);
  EXPECT_EQ(agent->learner().memory().completed_repetitions, 1);
  const AxisRepetitionReport truth = Truth(1)[0];
  ExpectSame(outbox.reports[0], truth);
  ExpectSame(outbox.reports[1], truth);
  EXPECT_EQ(agent->ignored().duplicate, 2);
}

TEST_F(AgentEndpointTest, ForeignSessionAndStaleRepetitionsAreIgnoredAndCounted) {
  RecordingOutbox outbox;
  auto agent = NewAgent(outbox, nullptr);
  agent->OnOutput(Output(1, 0), t0_);  // before any session is known
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  agent->OnOutput(Output(1, 0, kSession + 1), t0_);
  agent->OnRepetition(Repetition(1, repetition_t::END, kSession + 1), t0_);
  agent->OnRepetition(Repetition(1, repetition_t::STOP, kSession + 1), t0_);
  EXPECT_TRUE(outbox.inputs.empty());
  EXPECT_FALSE(agent->stopped());
  EXPECT_EQ(agent->ignored().foreign_session, 4);

  Feed(*agent, 1, 0, p_);
  agent->OnRepetition(Repetition(1, repetition_t::END), t0_);
  Feed(*agent, 2, 0, p_);
  agent->OnRepetition(Repetition(2, repetition_t::END), t0_);
  const size_t inputs = outbox.inputs.size();
  // Reps 1 and 2 are learned (rep 2, the last, would be a re-run: ALearnedRepetitionRunAgain...).
  agent->OnOutput(Output(1, 4), t0_);   // stale
  agent->OnOutput(Output(4, 0), t0_);   // rep 4 cannot run before 3
  axis_output_t beyond = Output(3, p_ + 1);
  agent->OnOutput(beyond, t0_);
  EXPECT_EQ(outbox.inputs.size(), inputs);
  EXPECT_EQ(agent->ignored().stale, 1);
  EXPECT_EQ(agent->ignored().out_of_range, 2);
  agent->OnRepetition(Repetition(1, repetition_t::STOP), t0_);
  EXPECT_TRUE(agent->stopped());
}

TEST_F(AgentEndpointTest, APinnedSessionIgnoresAForeignRunHeardFirst) {
  RecordingOutbox outbox;
  std::unique_ptr<AgentEndpoint> agent = NewAgent(outbox, nullptr, kSession);
  agent->OnRepetition(Repetition(1, repetition_t::START, kSession + 1), PlantTime());  // a rogue
  agent->OnOutput(Output(1, 0, kSession + 1), PlantTime());
  EXPECT_TRUE(outbox.inputs.empty()) << "nothing of a foreign run may be answered";
  EXPECT_EQ(agent->ignored().foreign_session, 2);
  agent->OnRepetition(Repetition(1, repetition_t::START), PlantTime());
  agent->OnOutput(Output(1, 0), PlantTime());
  ASSERT_EQ(outbox.inputs.size(), 1u);
  EXPECT_EQ(outbox.inputs.front().session, kSession);

  // Unpinned, the same rogue would have opened the run.
  RecordingOutbox unpinned_outbox;
  std::unique_ptr<AgentEndpoint> unpinned = NewAgent(unpinned_outbox, nullptr);
  unpinned->OnRepetition(Repetition(1, repetition_t::START, kSession + 1), PlantTime());
  EXPECT_EQ(unpinned->session(), kSession + 1);
}

TEST_F(AgentEndpointTest, RestartedMidRepetitionItAsksForTheRepetitionAgainAndResumes) {
  const std::vector<AxisRepetitionReport> truth = Truth(2);
  AgentStore store(dir_.string(), kAxis);
  {
    RecordingOutbox outbox;
    auto agent = NewAgent(outbox, &store);
    agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
    Feed(*agent, 1, 0, p_);
    agent->OnRepetition(Repetition(1, repetition_t::END), t0_);
    agent->OnRepetition(Repetition(2, repetition_t::START), t0_);
    Feed(*agent, 2, 0, 7);
  }  // killed in the middle of rep 2
  RecordingOutbox outbox;
  auto agent = NewAgent(outbox, &store);
  EXPECT_EQ(agent->learner().next_repetition(), 2);
  agent->OnRepetition(Repetition(2, repetition_t::START), t0_);  // heartbeat: the session
  agent->OnOutput(Output(2, 8), t0_);
  ASSERT_EQ(outbox.inputs.size(), 1u);
  EXPECT_EQ(outbox.inputs[0].restart, 1);
  EXPECT_EQ(outbox.inputs[0].step, 8);
  EXPECT_EQ(agent->restart_requests(), 1);
  Feed(*agent, 2, 0, p_);  // the plant runs rep 2 again
  for (int k = 0; k < p_; ++k) EXPECT_EQ(outbox.inputs[1 + k].u, truth[1].input(k)) << k;
  agent->OnRepetition(Repetition(2, repetition_t::END), t0_);
  ASSERT_EQ(outbox.reports.size(), 1u);
  ExpectSame(outbox.reports[0], truth[1]);
}

TEST_F(AgentEndpointTest, RestartedAfterItsAckItStillLearnsThatRepetition) {
  const AxisRepetitionReport truth = Truth(1)[0];
  AgentStore store(dir_.string(), kAxis);
  {
    RecordingOutbox outbox;
    auto agent = NewAgent(outbox, &store);
    agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
    Feed(*agent, 1, 0, p_);  // acked: the plant may report DONE
  }
  RecordingOutbox outbox;
  auto agent = NewAgent(outbox, &store);
  agent->OnRepetition(Repetition(1, repetition_t::END), t0_);
  ASSERT_EQ(outbox.reports.size(), 1u);
  ExpectSame(outbox.reports[0], truth);
}

TEST_F(AgentEndpointTest, RestartedAfterLearningItAnswersARepeatedEndWithTheSameReport) {
  const AxisRepetitionReport truth = Truth(1)[0];
  AgentStore store(dir_.string(), kAxis);
  {
    RecordingOutbox outbox;
    auto agent = NewAgent(outbox, &store);
    agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
    Feed(*agent, 1, 0, p_);
    agent->OnRepetition(Repetition(1, repetition_t::END), t0_);  // report lost on the way
  }
  RecordingOutbox outbox;
  auto agent = NewAgent(outbox, &store);
  EXPECT_EQ(agent->learner().next_repetition(), 2);
  agent->OnRepetition(Repetition(1, repetition_t::END), t0_);
  ASSERT_EQ(outbox.reports.size(), 1u);
  ExpectSame(outbox.reports[0], truth);
  EXPECT_EQ(agent->learner().memory().completed_repetitions, 1);
}

// Every process killed after the agents learned rep 2, before the coordinator's journal held
// it: the resumed coordinator runs rep 2 again. The restarted agent answers with the input it
// applied the first time (not its memory's, rep 3's), acks, and answers END(2) with its saved
// report; it learns nothing twice, and rep 3 goes on as without the kill.
TEST_F(AgentEndpointTest, ALearnedRepetitionRunAgainIsAnsweredWithWhatItApplied) {
  const std::vector<AxisRepetitionReport> truth = Truth(3);
  AgentStore store(dir_.string(), kAxis);
  {
    RecordingOutbox outbox;
    auto agent = NewAgent(outbox, &store);
    LearnRepetitions(*agent, 2);
  }
  RecordingOutbox outbox;
  AgentStore restarted_store(dir_.string(), kAxis);
  auto agent = NewAgent(outbox, &restarted_store);
  ASSERT_EQ(agent->learner().next_repetition(), 3);
  agent->OnRepetition(Repetition(2, repetition_t::START), t0_);
  Feed(*agent, 2, 0, p_);
  ASSERT_EQ(outbox.inputs.size(), static_cast<size_t>(p_ + 1));
  for (int k = 0; k < p_; ++k) {
    EXPECT_EQ(outbox.inputs[k].rep, 2);
    EXPECT_EQ(outbox.inputs[k].step, k);
    EXPECT_EQ(outbox.inputs[k].u, truth[1].input(k)) << k;
    EXPECT_NE(outbox.inputs[k].u, truth[2].input(k)) << "not the memory's next input";
    EXPECT_EQ(outbox.inputs[k].restart, 0);
    EXPECT_EQ(outbox.inputs[k].answers, Output(2, k).nonce);
  }
  EXPECT_EQ(outbox.inputs[p_].step, p_) << "the ack: the plant may report DONE(2)";
  EXPECT_EQ(agent->ignored().duplicate, p_ + 1) << "the same samples as the first time";
  EXPECT_EQ(agent->ignored().stale, 1) << "START(2) only: the agent is past it";
  agent->OnRepetition(Repetition(2, repetition_t::END), t0_);
  ASSERT_EQ(outbox.reports.size(), 1u);
  ExpectSame(outbox.reports[0], truth[1]);
  EXPECT_EQ(agent->learner().memory().completed_repetitions, 2);
  EXPECT_TRUE(agent->failure().empty()) << agent->failure();

  // Another sample than the first time is a conflict, and changes nothing.
  axis_output_t other = Output(2, 3);
  other.position += 1.0;
  agent->OnOutput(other, t0_);
  EXPECT_EQ(agent->ignored().conflicting, 1);
  EXPECT_EQ(outbox.inputs.back().u, truth[1].input(3));

  outbox.inputs.clear();
  agent->OnRepetition(Repetition(3, repetition_t::START), t0_);
  Feed(*agent, 3, 0, p_);
  for (int k = 0; k < p_; ++k) EXPECT_EQ(outbox.inputs[k].u, truth[2].input(k)) << k;
  agent->OnRepetition(Repetition(3, repetition_t::END), t0_);
  ASSERT_EQ(outbox.reports.size(), 2u);
  ExpectSame(outbox.reports[1], truth[2]);
}

// The newest memory slot damaged (a torn write, a bad disk): the agent resumes from the older
// slot and says so in one line; when the run is beyond what that slot learned, its failure
// names the damaged slot file instead of guessing at a missing --memory folder.
TEST_F(AgentEndpointTest, ADamagedNewestMemorySlotIsNamedOnResumeAndWhenTheRunIsAhead) {
  {
    AgentStore store(dir_.string(), kAxis);
    RecordingOutbox outbox;
    auto agent = NewAgent(outbox, &store);
    LearnRepetitions(*agent, 3);  // learned: 1 in slot a, 2 in b, 3 in a
  }
  const std::string slot = (dir_ / ("axis" + std::to_string(kAxis) + ".learned.a")).string();
  std::filesystem::resize_file(slot, std::filesystem::file_size(slot) / 2);  // torn
  AgentStore store(dir_.string(), kAxis);
  RecordingOutbox outbox;
  auto agent = NewAgent(outbox, &store);
  EXPECT_EQ(agent->learner().next_repetition(), 3) << "rep 2's memory, from slot b";
  EXPECT_EQ(agent->resume_note(),
            slot + " is damaged (truncated: missing the final 'end' line): resuming from the "
                   "other memory slot, 2 repetitions learned (if the damaged slot held a newer "
                   "one, that one is lost)");
  agent->OnRepetition(Repetition(4, repetition_t::START), t0_);
  agent->OnRepetition(Repetition(4, repetition_t::START), t0_ + milliseconds(600));
  EXPECT_EQ(agent->failure(),
            "axis_agent 1: the run is at repetition 4 but this agent's memory " + dir_.string() +
                " has learned 2 repetitions: it lost what it learned since: its newest memory "
                "slot " + slot + " is damaged (truncated: missing the final 'end' line) and the "
                "older slot was loaded; the run cannot go on without it: start it afresh (fresh "
                "--memory and --out)");

  // Intact slots: nothing to say.
  RecordingOutbox fresh_outbox;
  const test::FreshDir fresh_dir(test::CurrentTestName() + "_intact");
  AgentStore intact(fresh_dir.string(), kAxis);
  LearnRepetitions(*NewAgent(fresh_outbox, &intact), 2);
  EXPECT_EQ(NewAgent(fresh_outbox, &intact)->resume_note(), "");
}

TEST_F(AgentEndpointTest, AScenarioMismatchOrASilentCoordinatorEndsItWithAClearError) {
  RecordingOutbox outbox;
  // Of the run's session (given up front, as dlc launch does): a wrong setup, refused at once.
  auto agent = NewAgent(outbox, nullptr, kSession);
  repetition_t start = Repetition(1, repetition_t::START);
  start.steps = p_ + 1;
  agent->OnRepetition(start, t0_);
  EXPECT_NE(agent->failure().find("the coordinator runs p = 51 samples"), std::string::npos);

  // The same p at another sample time is another maneuver: refused with both Ts named.
  auto other_t = NewAgent(outbox, nullptr, kSession);
  repetition_t start_t = Repetition(1, repetition_t::START);
  start_t.sample_time = scenario_.sample_time / 2;
  other_t->OnRepetition(start_t, t0_);
  EXPECT_NE(other_t->failure().find("T = 0.01 s in lockstep mode, this agent's configuration p = 50 of T = 0.02 s"),
            std::string::npos)
      << other_t->failure();
  EXPECT_NE(other_t->failure().find("dlc split"), std::string::npos);

  auto silent = NewAgent(outbox, nullptr);
  silent->OnTimer(t0_ + seconds(10));
  EXPECT_NE(silent->failure().find("DLC_REPETITION"), std::string::npos) << silent->failure();

  auto no_plant = NewAgent(outbox, nullptr);
  no_plant->OnRepetition(Repetition(1, repetition_t::START), t0_);
  no_plant->OnRepetition(Repetition(1, repetition_t::START), t0_ + seconds(9));
  no_plant->OnTimer(t0_ + seconds(10));
  EXPECT_NE(no_plant->failure().find("AXIS1_OUTPUT"), std::string::npos) << no_plant->failure();
}

TEST_F(AgentEndpointTest, ANonFiniteOutputIsRejectedNeverLearnedAndIsNoSignOfThePlant) {
  RecordingOutbox outbox;
  auto agent = NewAgent(outbox, nullptr);
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  Feed(*agent, 1, 0, 2);
  for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
    axis_output_t m = Output(1, 3);
    m.position = bad;
    agent->OnOutput(m, t0_ + seconds(5));
  }
  EXPECT_EQ(outbox.inputs.size(), 3u) << "a rejected output is not answered";
  EXPECT_EQ(agent->ignored().rejected, 3);
  // Only NaN came from the plant since t0: the agent must still say the plant is silent.
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_ + seconds(9));
  EXPECT_EQ(agent->next_deadline(), t0_ + seconds(10));

  // The genuine outputs still make the uninterrupted learner's report, and no NaN reaches the
  // memory.
  Feed(*agent, 1, 3, p_);
  agent->OnRepetition(Repetition(1, repetition_t::END), t0_ + seconds(9));
  ASSERT_EQ(outbox.reports.size(), 1u);
  ExpectSame(outbox.reports[0], Truth(1)[0]);
  EXPECT_TRUE(agent->learner().memory().input.allFinite());
}

TEST_F(AgentEndpointTest, AVelocityLearnerRejectsANonFiniteVelocity) {
  RecordingOutbox outbox;
  AgentEndpoint::Options options;
  options.sample_time = scenario_.sample_time;
  AgentEndpoint agent(MakeAxisLearner(scenario_, kAxis), OutputKind::kVelocity, outbox, nullptr,
                      options, t0_);
  agent.OnRepetition(Repetition(1, repetition_t::START), t0_);
  axis_output_t m = Output(1, 0);  // velocity NaN: a plant without velocity
  agent.OnOutput(m, t0_);
  EXPECT_TRUE(outbox.inputs.empty());
  EXPECT_EQ(agent.ignored().rejected, 1);
  m.velocity = 0.5;
  agent.OnOutput(m, t0_);
  ASSERT_EQ(outbox.inputs.size(), 1u);
  EXPECT_EQ(agent.ignored().rejected, 1);
}

TEST_F(AgentEndpointTest, ADuplicateWithAnotherValueKeepsTheFirstAndIsCountedAsAConflict) {
  RecordingOutbox outbox;
  auto agent = NewAgent(outbox, nullptr);
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  Feed(*agent, 1, 0, 3);
  axis_output_t forged = Output(1, 3);
  forged.position += 1.0;
  agent->OnOutput(forged, t0_);
  ASSERT_EQ(outbox.inputs.size(), 5u);
  EXPECT_EQ(outbox.inputs[4].step, 3) << "answered again, as for any duplicate";
  EXPECT_EQ(outbox.inputs[4].u, outbox.inputs[3].u);
  EXPECT_EQ(agent->ignored().conflicting, 1);
  EXPECT_EQ(agent->ignored().duplicate, 0);
  Feed(*agent, 1, 4, p_);
  axis_output_t forged_last = Output(1, p_);
  forged_last.position = -1.0;
  agent->OnOutput(forged_last, t0_);
  EXPECT_EQ(outbox.inputs.back().step, p_);  // the ack again
  EXPECT_EQ(agent->ignored().conflicting, 2);
  agent->OnRepetition(Repetition(1, repetition_t::END), t0_);
  ASSERT_EQ(outbox.reports.size(), 1u);
  ExpectSame(outbox.reports[0], Truth(1)[0]);  // learned from the genuine samples
}

TEST(AgentStoreTest, MemoryAndReportRoundTripBitForBitInOneFile) {
  const test::FreshDir dir("agent_store");
  AgentStore store(dir.string(), 0);
  AxisMemory memory;
  memory.completed_repetitions = 3;
  memory.input = Eigen::VectorXd::Random(4) / 3.0;
  memory.last_error = Eigen::VectorXd::Random(4) * 1e-310;
  AxisRepetitionReport report;
  report.rep = 3;
  report.axis = 0;
  report.max_abs_error = 0.1 + 0.2;
  report.rms_error = std::nextafter(1.0, 2.0);
  report.desired = Eigen::VectorXd::Random(5);
  report.output = Eigen::VectorXd::Random(5) * 1e-300;
  report.input = Eigen::VectorXd::Random(4) * 1e300;
  store.SaveLearned({memory, report});
  const std::optional<AgentStore::Learned> learned = store.LoadLearned();
  ASSERT_TRUE(learned);
  EXPECT_EQ(learned->memory, memory);
  const AxisRepetitionReport* loaded = &learned->report;
  EXPECT_EQ(loaded->rep, 3);
  EXPECT_EQ(loaded->max_abs_error, report.max_abs_error);
  EXPECT_EQ(loaded->rms_error, report.rms_error);
  EXPECT_EQ(loaded->desired, report.desired);
  EXPECT_EQ(loaded->output, report.output);
  EXPECT_EQ(loaded->input, report.input);
  // A report of another repetition than the memory's is a programming error.
  report.rep = 2;
  EXPECT_THROW(store.SaveLearned({memory, report}), std::invalid_argument);
}

TEST_F(AgentEndpointTest, AMemoryOfAnotherRunIsRefusedWithinASecondNamingIt) {
  AgentStore store(dir_.string(), kAxis);
  {
    RecordingOutbox outbox;
    auto agent = NewAgent(outbox, &store);
    LearnRepetitions(*agent, 2);
  }  // the first run ends; a second run starts with the same --memory folder
  RecordingOutbox outbox;
  auto agent = NewAgent(outbox, &store);
  ASSERT_EQ(agent->learner().next_repetition(), 3);
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  EXPECT_TRUE(agent->failure().empty()) << "one START could be a delayed copy";
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_ + milliseconds(300));
  EXPECT_TRUE(agent->failure().empty());
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_ + milliseconds(550));
  EXPECT_NE(agent->failure().find("the run is at repetition 1 but this agent's memory " +
                                  dir_.string() + " has learned 2 repetitions: it is another "
                                  "run's memory; give a fresh --memory folder"),
            std::string::npos)
      << agent->failure();
}

TEST_F(AgentEndpointTest, ARefusedRunIsToldToThePlantAndTheCoordinator) {
  // issue 16: the second run of the separate-machines recipe with the same --memory folders
  // used to leave the plant and the coordinator blaming each other after their timeouts.
  AgentStore store(dir_.string(), kAxis);
  {
    RecordingOutbox outbox;
    auto agent = NewAgent(outbox, &store);
    LearnRepetitions(*agent, 2);
  }
  RecordingOutbox outbox;
  auto agent = NewAgent(outbox, &store);
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_ + milliseconds(550));
  ASSERT_FALSE(agent->failure().empty());
  // The plant hears a refusal on AXIS<i>_INPUT, the coordinator one on AXIS<i>_REPORT, each
  // kRefusalCopies times, of the run's session; the report says how much the memory learned.
  ASSERT_EQ(outbox.inputs.size(), static_cast<std::size_t>(kRefusalCopies));
  ASSERT_EQ(outbox.reports.size(), static_cast<std::size_t>(kRefusalCopies));
  for (const axis_input_t& input : outbox.inputs) {
    EXPECT_EQ(input.restart, kRefuse);
    EXPECT_EQ(input.session, kSession);
    EXPECT_EQ(input.answers, 0);
  }
  for (const axis_report_t& report : outbox.reports) {
    EXPECT_TRUE(IsRefusal(report));
    EXPECT_EQ(report.session, kSession);
    EXPECT_EQ(report.axis, kAxis);
    EXPECT_EQ(report.rep, 2) << "repetitions learned";
  }
  EXPECT_NE(DescribeAgentRefusal(kAxis, 2, 1).find("another run's memory"), std::string::npos);
}

// Lock-step too: a memory of another session that learned exactly 1 is at START(1) a
// repetition to replay by its count, and was taken; refused now at once, naming both sessions.
// So is a folder holding only another session's outputs of repetition 1 (acknowledged, not yet
// learned from): learned from, they would make this run's repetition 1 another run's.
TEST_F(AgentEndpointTest, AMemoryOfAnotherSessionIsRefusedEvenWhenItsCountFits) {
  constexpr int64_t kOther = kSession + 1;
  for (const bool learned_one : {true, false}) {
    const test::FreshDir dir(test::CurrentTestName() + (learned_one ? "_learned" : "_outputs"));
    AgentStore store(dir.string(), kAxis);
    {
      RecordingOutbox outbox;
      auto agent = NewAgent(outbox, &store);
      agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
      Feed(*agent, 1, 0, p_);  // acknowledged: the outputs are saved
      if (learned_one) agent->OnRepetition(Repetition(1, repetition_t::END), t0_);
      ASSERT_EQ(agent->learner().memory().completed_repetitions, learned_one ? 1 : 0);
    }
    const std::map<std::string, std::string> before = test::FolderBytes(dir.path());
    RecordingOutbox outbox;
    auto agent = NewAgent(outbox, &store);
    agent->OnRepetition(Repetition(1, repetition_t::START, kOther), t0_);
    EXPECT_NE(agent->failure().find(
                  "the run is session " + std::to_string(kOther) + " but this agent's memory " +
                  dir.string() + " was written in session " + std::to_string(kSession) + " (" +
                  (learned_one ? "1 repetition" : "0 repetitions") + " learned): it is another "
                  "run's memory"),
              std::string::npos)
        << agent->failure();
    ASSERT_EQ(outbox.reports.size(), static_cast<std::size_t>(kRefusalCopies)) << learned_one;
    EXPECT_EQ(RefusedMemorySession(outbox.reports.front()), kSession);
    agent->OnOutput(Output(1, 0, kOther), t0_);
    EXPECT_EQ(outbox.inputs.size(), static_cast<std::size_t>(kRefusalCopies))
        << "only the refusals: no output answered";
    EXPECT_EQ(test::FolderBytes(dir.path()), before) << "nothing lost or overwritten";
  }
}

// Given --session, an agent refuses another session's memory as it starts, heard only by the
// peers listening then. A coordinator started after it (processes are started by hand, in any
// order) must hear it too, not time out blaming a silent agent: the agent keeps refusing until
// the first message of the run's coordinator, which it answers with its refusal again, or until
// its peer timeout; it ends with the same refusal line either way.
TEST_F(AgentEndpointTest, AnAgentRefusingAtStartIsHeardByACoordinatorStartedAfterIt) {
  constexpr int64_t kRun = kSession + 5;
  AgentStore store(dir_.string(), kAxis);
  {
    RecordingOutbox outbox;
    auto agent = NewAgent(outbox, &store);  // adopts kSession: its memory is kSession's
    LearnRepetitions(*agent, 2);
  }
  const std::string refusal =
      "axis_agent 1: the run is session " + std::to_string(kRun) + " but this agent's memory " +
      dir_.string() + " was written in session " + std::to_string(kSession) +
      " (2 repetitions learned): it is another run's memory; give a fresh --memory folder (or "
      "delete " + dir_.string() + "), or continue that run (dlc launch --resume, or every "
      "process with --session " + std::to_string(kSession) + ")";
  // All `outbox` holds: `copies` refusals of kRun by this agent, to the plant and the coordinator.
  const auto expect_refusals = [&](const RecordingOutbox& outbox, std::size_t copies) {
    ASSERT_EQ(outbox.inputs.size(), copies);
    ASSERT_EQ(outbox.reports.size(), copies);
    for (const axis_input_t& input : outbox.inputs) {
      EXPECT_EQ(input.restart, kRefuse);
      EXPECT_EQ(input.session, kRun);
    }
    for (const axis_report_t& report : outbox.reports) {
      EXPECT_TRUE(IsRefusal(report));
      EXPECT_EQ(report.session, kRun);
      EXPECT_EQ(report.rep, 2) << "repetitions learned";
      EXPECT_EQ(RefusedMemorySession(report), kSession);
    }
  };
  const auto copies = static_cast<std::size_t>(kRefusalCopies);
  for (const int8_t phase : {repetition_t::START, repetition_t::END, repetition_t::STOP,
                             repetition_t::ABORT}) {
    SCOPED_TRACE("the coordinator's first message: phase " + std::to_string(phase));
    RecordingOutbox outbox;
    auto agent = NewAgent(outbox, &store, kRun);
    // Refused at construction, for the peers listening now.
    EXPECT_EQ(agent->stage(), AgentEndpoint::Stage::kRefusing);
    EXPECT_FALSE(agent->finished());
    EXPECT_EQ(agent->failure(), refusal);
    EXPECT_EQ(agent->RefusingNote(),
              refusal + " (refusing: it tells the coordinator of session " +
                  std::to_string(kRun) + " again as soon as it hears it, within --peer-timeout "
                  "10 s, then exits)");
    expect_refusals(outbox, copies);
    // Nothing else is answered meanwhile: another session's coordinator, the plant's outputs.
    agent->OnRepetition(Repetition(1, repetition_t::START, kSession), t0_ + seconds(1));
    agent->OnOutput(Output(1, 0, kRun), t0_ + seconds(1));
    agent->OnTimer(t0_ + seconds(6));
    EXPECT_EQ(agent->stage(), AgentEndpoint::Stage::kRefusing);
    expect_refusals(outbox, copies);
    // The run's coordinator, started 6 s after the agent: it hears the refusal now.
    agent->OnRepetition(Repetition(1, phase, kRun), t0_ + seconds(6));
    EXPECT_TRUE(agent->finished());
    EXPECT_EQ(agent->stage(), AgentEndpoint::Stage::kFailed) << "refused, not stopped";
    EXPECT_EQ(agent->failure(), refusal);
    EXPECT_EQ(agent->RefusingNote(), "");
    expect_refusals(outbox, 2 * copies);
    agent->OnRepetition(Repetition(1, repetition_t::START, kRun), t0_ + seconds(7));
    expect_refusals(outbox, 2 * copies);
  }

  // No coordinator within the peer timeout: it ends then, naming its refusal (not the
  // coordinator's silence).
  RecordingOutbox outbox;
  auto lonely = NewAgent(outbox, &store, kRun);
  lonely->OnTimer(t0_ + milliseconds(9999));
  EXPECT_EQ(lonely->stage(), AgentEndpoint::Stage::kRefusing);
  EXPECT_EQ(lonely->next_deadline(), t0_ + seconds(10));
  lonely->OnTimer(t0_ + seconds(10));
  EXPECT_EQ(lonely->stage(), AgentEndpoint::Stage::kFailed);
  EXPECT_EQ(lonely->failure(), refusal);
  expect_refusals(outbox, copies);
}

TEST_F(AgentEndpointTest, AStartOfAnotherSplitIsRefusedToThePeersAtOnce) {
  RecordingOutbox outbox;
  auto agent = NewAgent(outbox, nullptr, kSession);
  repetition_t other = Repetition(1, repetition_t::START);
  other.mode = repetition_t::REALTIME;
  agent->OnRepetition(other, t0_);
  EXPECT_NE(agent->failure().find("in realtime mode, this agent's configuration"),
            std::string::npos)
      << agent->failure();
  ASSERT_FALSE(outbox.reports.empty());
  EXPECT_TRUE(IsRefusal(outbox.reports.front()));
  EXPECT_EQ(outbox.reports.front().rep, 0);
  // Learned 0 at repetition 1 fits the run: the coordinator blames the split, not the memory.
  EXPECT_NE(DescribeAgentRefusal(kAxis, 0, 1).find("its file is of another split"),
            std::string::npos);
  ASSERT_FALSE(outbox.inputs.empty());
  EXPECT_EQ(outbox.inputs.front().restart, kRefuse);
}

// Before a session is known, a run of another p, T or mode is anybody's (a stranger on the
// network): it must neither open the session nor stop the agent, which then runs its own run.
TEST_F(AgentEndpointTest, AStrangersStartOfAnotherShapeNeverStopsAnAgentWaitingForItsRun) {
  RecordingOutbox outbox;
  auto agent = NewAgent(outbox, nullptr);  // no --session: it adopts the first run that fits
  repetition_t other_p = Repetition(3, repetition_t::START, kSession + 1);
  other_p.steps = p_ + 1;
  repetition_t other_t = Repetition(1, repetition_t::START, kSession + 2);
  other_t.sample_time = std::nextafter(scenario_.sample_time, 1.0);  // one ulp off: another T
  repetition_t other_mode = Repetition(1, repetition_t::END, kSession + 3);
  other_mode.mode = repetition_t::BATCH;
  // Repeated for longer than any grace a refusal could have (0.5 s), well within the timeout.
  for (int i = 0; i < 40; ++i) {
    const auto at = t0_ + milliseconds(50 * i);
    agent->OnRepetition(other_p, at);
    agent->OnRepetition(other_t, at);
    agent->OnRepetition(other_mode, at);
    agent->OnTimer(at);
  }
  EXPECT_EQ(agent->failure(), "");
  EXPECT_EQ(agent->stage(), AgentEndpoint::Stage::kAwaitingSession);
  EXPECT_EQ(agent->session(), 0) << "a run of another shape adopted";
  EXPECT_EQ(agent->ignored().out_of_range, 120);
  EXPECT_TRUE(outbox.inputs.empty()) << "refused (or answered) a stranger's run";
  EXPECT_TRUE(outbox.reports.empty()) << "refused (or answered) a stranger's run";

  // Its own run, heard after all that, is run as if the stranger had never been there.
  LearnRepetitions(*agent, 2);
  EXPECT_EQ(agent->session(), kSession);
  EXPECT_EQ(agent->failure(), "");
  const std::vector<AxisRepetitionReport> truth = Truth(2);
  ASSERT_EQ(outbox.reports.size(), 2u);
  for (int j = 0; j < 2; ++j) ExpectSame(outbox.reports[j], truth[j]);

  // Its own coordinator never heard: the timeout's line names what it heard instead.
  RecordingOutbox lonely_outbox;
  auto lonely = NewAgent(lonely_outbox, nullptr);
  lonely->OnRepetition(other_p, t0_);
  lonely->OnTimer(t0_ + seconds(10));
  EXPECT_EQ(lonely->failure(),
            "axis_agent 1: no START on DLC_REPETITION within 10 s: is the coordinator running "
            "(same --lcm-url)? (heard only: the coordinator runs p = 51 samples of T = 0.02 s in "
            "lockstep mode, this agent's configuration p = 50 of T = 0.02 s in lockstep mode: "
            "give every process the files of one dlc split (or the same scenario and --set "
            "options))");
  EXPECT_TRUE(lonely_outbox.reports.empty());
}

TEST_F(AgentEndpointTest, TheCoordinatorsAbortEndsTheAgentAtOnce) {
  RecordingOutbox outbox;
  auto agent = NewAgent(outbox, nullptr);
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  agent->OnRepetition(Repetition(1, repetition_t::ABORT, kSession + 1), t0_);
  EXPECT_TRUE(agent->failure().empty()) << "another session's abort is not ours";
  agent->OnRepetition(Repetition(1, repetition_t::ABORT), t0_ + milliseconds(1));
  EXPECT_NE(agent->failure().find("axis_agent 1: the coordinator ended the run at repetition 1: "
                                  "another process refused it"),
            std::string::npos)
      << agent->failure();
  EXPECT_TRUE(outbox.reports.empty()) << "an abort is not refused back";
}

TEST_F(AgentEndpointTest, AnAbortOfThePinnedSessionEndsTheAgentBeforeAnyStart) {
  // Subscribed after the coordinator's START, the agent hears the ABORT first: given the
  // session, it is the run's and ends the agent now, not at its peer timeout.
  RecordingOutbox outbox;
  auto pinned = NewAgent(outbox, nullptr, kSession);
  pinned->OnRepetition(Repetition(1, repetition_t::ABORT, kSession + 1), t0_);
  EXPECT_TRUE(pinned->failure().empty()) << "another session's abort is not ours";
  pinned->OnRepetition(Repetition(1, repetition_t::ABORT), t0_ + milliseconds(1));
  EXPECT_NE(pinned->failure().find("the coordinator ended the run at repetition 1"),
            std::string::npos)
      << pinned->failure();
  auto unpinned = NewAgent(outbox, nullptr);
  unpinned->OnRepetition(Repetition(1, repetition_t::ABORT), t0_);
  EXPECT_TRUE(unpinned->failure().empty()) << "without --session an ABORT may be a stranger's";
  EXPECT_TRUE(outbox.reports.empty());
}

TEST_F(AgentEndpointTest, ADelayedStartOfAnEarlierRepetitionIsNoReasonToFail) {
  AgentStore store(dir_.string(), kAxis);
  RecordingOutbox outbox;
  auto agent = NewAgent(outbox, &store);
  LearnRepetitions(*agent, 2);
  // next = 3: a late copy of START(1), then the run goes on with START(3) for seconds.
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  for (int i = 1; i <= 40; ++i) {
    agent->OnRepetition(Repetition(3, repetition_t::START), t0_ + milliseconds(50 * i));
  }
  EXPECT_TRUE(agent->failure().empty()) << agent->failure();
  EXPECT_EQ(agent->ignored().stale, 1);
}

TEST_F(AgentEndpointTest, AnAgentThatLostItsMemoryIsRefusedWhenTheRunIsAhead) {
  RecordingOutbox outbox;
  auto agent = NewAgent(outbox, nullptr);  // restarted without --memory in the middle of a run
  agent->OnRepetition(Repetition(5, repetition_t::START), t0_);
  agent->OnRepetition(Repetition(5, repetition_t::START), t0_ + milliseconds(600));
  EXPECT_NE(agent->failure().find("has learned 0 repetitions: it lost what it learned"),
            std::string::npos)
      << agent->failure();
}

// Learning past what a double holds: an error whose rms overflows is still reported (the
// coordinator stops the run on it) and the agent says why it stopped; an input that overflowed
// ends the agent at the START that would play it, instead of sending it to the plant.
TEST_F(AgentEndpointTest, ALearningThatOverflowsIsReportedAndEndsTheAgent) {
  RecordingOutbox outbox;
  auto agent = NewAgent(outbox, nullptr);
  agent->OnRepetition(Repetition(1, repetition_t::START), t0_);
  for (int k = 0; k <= p_; ++k) {
    axis_output_t huge = Output(1, k);
    huge.position = 1e200;  // finite, but e(k)² is not
    agent->OnOutput(huge, PlantTime());
  }
  agent->OnRepetition(Repetition(1, repetition_t::END), t0_);
  ASSERT_EQ(outbox.reports.size(), 1u) << "reported all the same";
  EXPECT_TRUE(std::isinf(outbox.reports[0].rms_error));
  EXPECT_EQ(agent->diverged().rfind("repetition 1, axis 1: rms(e) inf is not finite: learning "
                                    "runs away",
                                    0),
            0u)
      << agent->diverged();
  EXPECT_FALSE(agent->finished()) << "it waits for the coordinator's STOP";
  agent->OnRepetition(Repetition(1, repetition_t::STOP), t0_);
  EXPECT_TRUE(agent->stopped());
  EXPECT_EQ(agent->failure(), "");

  // A gain of 1e300 and |e| near 1e10: e and its rms are finite, u + L e is not.
  scenario_.axes[kAxis].gain = 1e300;
  RecordingOutbox second;
  auto overflowing = NewAgent(second, nullptr);
  overflowing->OnRepetition(Repetition(1, repetition_t::START), t0_);
  for (int k = 0; k <= p_; ++k) {
    axis_output_t large = Output(1, k);
    large.position = 1e10;
    overflowing->OnOutput(large, PlantTime());
  }
  overflowing->OnRepetition(Repetition(1, repetition_t::END), t0_);
  ASSERT_EQ(second.reports.size(), 1u);
  EXPECT_TRUE(std::isfinite(second.reports[0].rms_error));
  EXPECT_FALSE(overflowing->finished());
  const size_t inputs = second.inputs.size();
  overflowing->OnRepetition(Repetition(2, repetition_t::START), t0_);
  EXPECT_EQ(overflowing->failure(),
            "axis_agent 1: stopped at repetition 1, axis 1: the input learned for repetition 2 "
            "is not finite: learning runs away (dlc analyze says whether it converges); lower "
            "learning.eigenvalue or the gain, and set limits.max_input to stop such a run "
            "before it overflows");
  overflowing->OnOutput(Output(2, 0), PlantTime());
  EXPECT_EQ(second.inputs.size(), inputs) << "no input that is not a number goes out";
}

}  // namespace
}  // namespace dlc
