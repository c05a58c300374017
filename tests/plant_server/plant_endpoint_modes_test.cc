// PlantEndpoint in protocol.mode realtime and batch, driven message by message with explicit
// time: the clock's deadlines, what is held, what a table may and may not change, and the
// histories against the plant stepped by hand.
#include <memory>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "plant_server/plant_endpoint.h"
#include "dlc/common/input_digest.h"
#include "dlc/plants/plant_registry.h"
#include "dlc/protocol/protocol_mode_wire.h"
#include "tests/support/failing_plant.h"
#include "tests/support/recording_outboxes.h"
#include "tests/support/repetition_message.h"

namespace dlc {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

using RecordingOutbox = test::RecordingPlantOutbox;

constexpr int64_t kSession = 77;
constexpr int8_t kDone = plant_status_t::DONE;
constexpr int8_t kFailed = plant_status_t::FAILED;

// Example 1 with a = 5 and p = 5 (T = 0.2 s): short enough to follow every step.
Scenario Small() {
  return LoadScenario(DLC_SOURCE_DIR "/scenarios/example1.yaml",
                      {"plant.coupling=5", "sample_time=0.2"});
}

class PlantModesTest : public ::testing::Test {
 protected:
  // `fail_at` >= 0: the plant's step fail_at throws PlantFailure (test::FailingPlant).
  void Make(ProtocolMode mode, double time_scale, int fail_at = -1) {
    std::unique_ptr<Plant> plant = MakePlant(scenario_);
    if (fail_at >= 0) plant = std::make_unique<test::FailingPlant>(std::move(plant), fail_at);
    PlantEndpoint::Options options;
    options.mode = mode;
    options.time_scale = time_scale;
    options.retransmit_interval = milliseconds(20);
    endpoint_ = std::make_unique<PlantEndpoint>(std::move(plant), outbox_, options, t0_);
    mode_ = mode;
  }
  repetition_t Start(int rep) const {
    repetition_t m = test::RepetitionMessage(kSession, rep, p_, repetition_t::START,
                                             scenario_.sample_time);
    m.mode = WireMode(mode_);
    return m;
  }
  static axis_input_t Input(int rep, int step, double u) {
    axis_input_t m{};
    m.session = kSession;
    m.rep = rep;
    m.step = step;
    m.u = u;
    return m;
  }
  axis_input_t Bound(int axis, const axis_input_t& input) const {
    return test::Answering(outbox_, axis, input);
  }
  static axis_table_t Table(int rep, std::vector<double> u) {
    axis_table_t m{};
    m.session = kSession;
    m.rep = rep;
    m.num_inputs = static_cast<int32_t>(u.size());
    m.input = std::move(u);
    return m;
  }
  std::vector<double> TableOf(int axis) const {
    std::vector<double> u;
    for (int k = 0; k < p_; ++k) u.push_back(0.01 * (axis + 1) * (k + 1));
    return u;
  }
  // The plant stepped by hand with `inputs[axis][k]`: each axis's positions y(0..p).
  std::vector<std::vector<double>> Truth(const std::vector<std::vector<double>>& inputs) const {
    std::unique_ptr<Plant> plant = MakePlant(scenario_);
    plant->Reset();
    std::vector<std::vector<double>> y(2);
    for (int k = 0; k <= p_; ++k) {
      const std::vector<JointMeasurement> m = plant->Measure();
      for (int i = 0; i < 2; ++i) y[i].push_back(m[i].position);
      if (k < p_) plant->Step(Eigen::Vector2d(inputs[0][k], inputs[1][k]));
    }
    return y;
  }
  const axis_history_t& LastHistory(int axis) const {
    for (auto it = outbox_.histories.rbegin(); it != outbox_.histories.rend(); ++it) {
      if (it->first == axis) return it->second;
    }
    throw std::logic_error("no history");
  }

  Scenario scenario_ = Small();
  int p_ = scenario_.steps();
  RecordingOutbox outbox_;
  PlantEndpoint::TimePoint t0_{};
  ProtocolMode mode_ = ProtocolMode::kLockstep;
  std::unique_ptr<PlantEndpoint> endpoint_;
};

TEST_F(PlantModesTest, BatchPlaysTheTablesAtOnceAndSendsWhatItApplied) {
  Make(ProtocolMode::kBatch, 0.0);
  ASSERT_EQ(p_, 5);
  endpoint_->OnRepetition(Start(1), t0_);
  EXPECT_TRUE(outbox_.outputs.empty()) << "no per-sample traffic in batch";
  endpoint_->OnTable(0, Table(1, TableOf(0)), t0_);
  EXPECT_TRUE(outbox_.histories.empty()) << "played before every table was in";
  endpoint_->OnTable(1, Table(1, TableOf(1)), t0_);
  ASSERT_EQ(outbox_.histories.size(), 2u);
  const auto truth = Truth({TableOf(0), TableOf(1)});
  for (int i = 0; i < 2; ++i) {
    const axis_history_t& h = LastHistory(i);
    EXPECT_EQ(h.rep, 1);
    EXPECT_EQ(h.position, truth[i]);  // bit for bit
    EXPECT_EQ(h.input, TableOf(i));
    EXPECT_EQ(h.held, std::vector<int8_t>(p_, 0));
  }
  // DONE as the histories go (docs/protocol.md §6.5), with what was applied: the agents report
  // as they learn, and the coordinator checks their reports against it.
  EXPECT_EQ(endpoint_->state(), kDone);
  ASSERT_FALSE(outbox_.statuses.empty());
  const plant_status_t& done = outbox_.statuses.back();
  EXPECT_EQ(done.state, kDone);
  ASSERT_EQ(done.applied_digest.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const std::vector<double> table = TableOf(i);
    const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(table.data(), p_);
    EXPECT_EQ(done.applied_digest[i], static_cast<int64_t>(InputDigest::Of(u)));
  }
  const std::size_t statuses = outbox_.statuses.size();
  endpoint_->OnInput(0, Bound(0, Input(1, p_, 0.0)), t0_);
  endpoint_->OnInput(1, Bound(1, Input(1, p_, 0.0)), t0_);
  EXPECT_EQ(endpoint_->state(), kDone);
  EXPECT_EQ(outbox_.statuses.size(), statuses) << "DONE is said once";
  EXPECT_EQ(endpoint_->timing().count(), 0u);
}

// Batch's next START ends the delivering as the last acknowledgement would: the coordinator
// sends it only with every report in, so every agent has learned. Until then the history of an
// axis that has not acknowledged goes again.
TEST_F(PlantModesTest, BatchTakesTheNextStartBeforeEveryAcknowledgement) {
  Make(ProtocolMode::kBatch, 0.0);
  endpoint_->OnRepetition(Start(1), t0_);
  endpoint_->OnTable(0, Table(1, TableOf(0)), t0_);
  endpoint_->OnTable(1, Table(1, TableOf(1)), t0_);
  ASSERT_EQ(outbox_.histories.size(), 2u);
  endpoint_->OnInput(0, Bound(0, Input(1, p_, 0.0)), t0_);
  endpoint_->OnTimer(t0_ + milliseconds(30));
  ASSERT_EQ(outbox_.histories.size(), 3u) << "the unacknowledged history again";
  EXPECT_EQ(outbox_.histories.back().first, 1);
  endpoint_->OnRepetition(Start(2), t0_ + milliseconds(40));
  EXPECT_EQ(endpoint_->rep(), 2);
  EXPECT_NE(endpoint_->state(), kDone) << "collecting rep 2";
  endpoint_->OnTimer(t0_ + milliseconds(80));
  EXPECT_EQ(outbox_.histories.size(), 3u) << "rep 1's delivering is over";
  const axis_input_t overtaken = Bound(1, Input(1, p_, 0.0));
  endpoint_->OnInput(1, overtaken, t0_ + milliseconds(90));
  EXPECT_EQ(endpoint_->ignored().total(), 0) << "the acknowledgement START(2) overtook";
  endpoint_->OnInput(1, overtaken, t0_ + milliseconds(91));
  EXPECT_EQ(endpoint_->ignored().stale, 1) << "a copy of it";
  endpoint_->OnTable(0, Table(2, TableOf(0)), t0_ + milliseconds(90));
  endpoint_->OnTable(1, Table(2, TableOf(1)), t0_ + milliseconds(90));
  EXPECT_EQ(outbox_.histories.size(), 5u) << "rep 2 played";
  EXPECT_EQ(outbox_.histories.back().second.rep, 2);
}

// Each agent sends its next table right after its report (docs/protocol.md §6.4): the plant
// keeps the tables of rep + 1 heard while rep is delivered or done, the first of each axis, and
// plays them as soon as START(rep + 1) comes. Not a table two ahead, nor one before rep is
// played.
TEST_F(PlantModesTest, BatchKeepsTheTablesSentAheadAndPlaysThemAtTheNextStart) {
  Make(ProtocolMode::kBatch, 0.0);
  endpoint_->OnRepetition(Start(1), t0_);
  endpoint_->OnTable(0, Table(2, TableOf(0)), t0_);
  EXPECT_EQ(endpoint_->ignored().out_of_range, 1) << "rep 1 is not played yet";
  endpoint_->OnTable(0, Table(1, TableOf(0)), t0_);
  endpoint_->OnTable(1, Table(1, TableOf(1)), t0_);
  ASSERT_EQ(outbox_.histories.size(), 2u);
  // Rep 1 delivered (axis 1 not acknowledged yet): the tables of rep 2 come ahead of START(2).
  endpoint_->OnInput(0, Bound(0, Input(1, p_, 0.0)), t0_);
  const std::vector<double> next0 = TableOf(1), next1 = TableOf(0);
  endpoint_->OnTable(0, Table(2, next0), t0_);
  endpoint_->OnTable(1, Table(3, next1), t0_);
  EXPECT_EQ(endpoint_->ignored().out_of_range, 2) << "two ahead";
  endpoint_->OnTable(1, Table(2, next1), t0_);
  std::vector<double> forged = next0;
  forged[1] = 99.0;
  endpoint_->OnTable(0, Table(2, forged), t0_);
  EXPECT_EQ(endpoint_->ignored().conflicting, 1) << "the first table ahead stays";
  endpoint_->OnTable(0, Table(2, next0), t0_);
  EXPECT_EQ(endpoint_->ignored().duplicate, 1);
  EXPECT_EQ(outbox_.histories.size(), 2u) << "nothing played before START(2)";
  endpoint_->OnRepetition(Start(2), t0_ + milliseconds(1));
  ASSERT_EQ(outbox_.histories.size(), 4u) << "rep 2 played at its START";
  const auto truth = Truth({next0, next1});
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(LastHistory(i).rep, 2);
    EXPECT_EQ(LastHistory(i).position, truth[i]);  // bit for bit
  }
  // The tables ahead were used up: START(3) collects afresh.
  endpoint_->OnInput(0, Bound(0, Input(2, p_, 0.0)), t0_ + milliseconds(2));
  endpoint_->OnInput(1, Bound(1, Input(2, p_, 0.0)), t0_ + milliseconds(2));
  endpoint_->OnRepetition(Start(3), t0_ + milliseconds(3));
  EXPECT_EQ(outbox_.histories.size(), 4u) << "rep 3 waits for its tables";
  endpoint_->OnTable(0, Table(3, TableOf(0)), t0_ + milliseconds(4));
  endpoint_->OnTable(1, Table(3, TableOf(1)), t0_ + milliseconds(4));
  EXPECT_EQ(outbox_.histories.size(), 6u);
}

TEST_F(PlantModesTest, ATableIsKeptOnceInAndARepeatedOneAsksForTheHistoryAgain) {
  Make(ProtocolMode::kBatch, 0.0);
  endpoint_->OnRepetition(Start(1), t0_);
  endpoint_->OnTable(0, Table(1, TableOf(0)), t0_);
  std::vector<double> forged = TableOf(0);
  forged[2] = 99.0;
  endpoint_->OnTable(0, Table(1, forged), t0_);
  EXPECT_EQ(endpoint_->ignored().conflicting, 1);
  endpoint_->OnTable(1, Table(1, {1.0, 2.0}), t0_);  // another p
  EXPECT_EQ(endpoint_->ignored().out_of_range, 1);
  std::vector<double> bad = TableOf(1);
  bad[0] = std::nan("");
  endpoint_->OnTable(1, Table(1, bad), t0_);
  EXPECT_EQ(endpoint_->ignored().rejected, 1);
  EXPECT_TRUE(outbox_.histories.empty());
  endpoint_->OnTable(1, Table(1, TableOf(1)), t0_);
  ASSERT_EQ(outbox_.histories.size(), 2u);
  EXPECT_EQ(LastHistory(0).input, TableOf(0)) << "the first table stays";
  // Axis 1 acknowledges; axis 0 sends its table again (it lacks the history): sent again.
  endpoint_->OnInput(1, Bound(1, Input(1, p_, 0.0)), t0_);
  endpoint_->OnTable(0, Table(1, TableOf(0)), t0_ + milliseconds(5));
  ASSERT_EQ(outbox_.histories.size(), 3u);
  EXPECT_EQ(outbox_.histories.back().first, 0);
  EXPECT_EQ(endpoint_->retransmissions(), 1);
  // And unasked, after the retransmit interval.
  endpoint_->OnTimer(t0_ + milliseconds(30));
  EXPECT_EQ(outbox_.histories.size(), 4u);
}

TEST_F(PlantModesTest, BatchOnTheClockStepsAtItsDeadlines) {
  Make(ProtocolMode::kBatch, 0.5);  // period 0.1 s
  endpoint_->OnRepetition(Start(1), t0_);
  const auto in = t0_ + milliseconds(3);
  endpoint_->OnTable(0, Table(1, TableOf(0)), in);
  endpoint_->OnTable(1, Table(1, TableOf(1)), in);
  EXPECT_EQ(endpoint_->step(), 1) << "step 0 at once";
  EXPECT_EQ(endpoint_->next_deadline(), in + milliseconds(100));
  endpoint_->OnTimer(in + milliseconds(100) + std::chrono::microseconds(250));
  EXPECT_EQ(endpoint_->step(), 2);
  // Three periods late: every step due is played at once; absolute deadlines, no drift.
  endpoint_->OnTimer(in + milliseconds(400));
  EXPECT_EQ(endpoint_->step(), 5);
  ASSERT_EQ(outbox_.histories.size(), 2u);
  EXPECT_EQ(endpoint_->timing().count(), 5u);
  EXPECT_EQ(endpoint_->timing().max(), 0.2) << "step 2 was due at +200 ms, played at +400";
  EXPECT_EQ(endpoint_->timing().overruns(), 2u) << "steps 2 and 3 lost a whole period";
  EXPECT_EQ(LastHistory(1).position, Truth({TableOf(0), TableOf(1)})[1]);
}

TEST_F(PlantModesTest, RealtimeHoldsWhatIsLateAndStartsItsClockWithEveryFirstInput) {
  Make(ProtocolMode::kRealtime, 0.5);  // period 0.1 s
  endpoint_->OnRepetition(Start(1), t0_);
  ASSERT_EQ(outbox_.outputs.size(), 2u);  // y(0)
  endpoint_->OnTimer(t0_ + milliseconds(25));  // no u(0) yet: y(0) again, the clock waits
  EXPECT_EQ(outbox_.outputs.size(), 4u);
  EXPECT_EQ(endpoint_->step(), 0);
  const auto go = t0_ + milliseconds(30);
  endpoint_->OnInput(0, Bound(0, Input(1, 0, 0.5)), go);
  endpoint_->OnInput(1, Bound(1, Input(1, 0, 0.25)), go);
  EXPECT_EQ(endpoint_->step(), 1) << "u(0) applied once every axis has one";
  // Step 1: axis 0 in time, axis 1 late (after the deadline at go + 100 ms).
  endpoint_->OnInput(0, Bound(0, Input(1, 1, 0.75)), go + milliseconds(60));
  endpoint_->OnTimer(go + milliseconds(100));
  EXPECT_EQ(endpoint_->step(), 2);
  endpoint_->OnInput(1, Bound(1, Input(1, 1, 0.125)), go + milliseconds(101));
  EXPECT_EQ(endpoint_->ignored().stale, 1) << "too late is stale, not applied";
  for (int k = 2; k < p_; ++k) {
    endpoint_->OnInput(0, Bound(0, Input(1, k, 0.5)), go + milliseconds(100 * k - 10));
    endpoint_->OnInput(1, Bound(1, Input(1, k, 0.5)), go + milliseconds(100 * k - 10));
    endpoint_->OnTimer(go + milliseconds(100 * k));
  }
  ASSERT_EQ(outbox_.histories.size(), 2u);
  EXPECT_EQ(endpoint_->misses(), 1);
  EXPECT_EQ(endpoint_->misses_this_repetition(), (std::vector<int>{0, 1}));
  const axis_history_t& h = LastHistory(1);
  EXPECT_EQ(h.input, (std::vector<double>{0.25, 0.25, 0.5, 0.5, 0.5})) << "u(1) held = u(0)";
  EXPECT_EQ(h.held, (std::vector<int8_t>{0, 1, 0, 0, 0}));
  EXPECT_EQ(h.position,
            Truth({{0.5, 0.75, 0.5, 0.5, 0.5}, {0.25, 0.25, 0.5, 0.5, 0.5}})[1]);
  endpoint_->OnInput(0, Bound(0, Input(1, p_, 0.0)), go + milliseconds(450));
  endpoint_->OnInput(1, Bound(1, Input(1, p_, 0.0)), go + milliseconds(450));
  ASSERT_EQ(endpoint_->state(), kDone);
  EXPECT_EQ(outbox_.statuses.back().misses, (std::vector<int32_t>{0, 1}));
  EXPECT_EQ(outbox_.statuses.back().total_misses, 1);
}

// A step the plant cannot take, in either playing stage: the plant ends naming the repetition
// and the sample, tells the coordinator (PLANT_STATUS FAILED there) and plays nothing more.
TEST_F(PlantModesTest, AStepThePlantCannotTakeEndsItInBatchAndRealtime) {
  const std::string line =
      std::string("plant_server: repetition 1, sample 2: ") + test::FailingPlant::kWhat;
  auto expect_failed_at_2 = [&] {
    EXPECT_EQ(endpoint_->failure(), line);
    EXPECT_EQ(endpoint_->step(), 2);
    EXPECT_TRUE(outbox_.histories.empty()) << "no history of a repetition not played";
    ASSERT_FALSE(outbox_.statuses.empty());
    EXPECT_EQ(outbox_.statuses.back().state, kFailed);
    EXPECT_EQ(outbox_.statuses.back().rep, 1);
    EXPECT_EQ(outbox_.statuses.back().step, 2);
  };
  // Batch, at once: the tape stops at the step that failed.
  Make(ProtocolMode::kBatch, 0.0, /*fail_at=*/2);
  endpoint_->OnRepetition(Start(1), t0_);
  endpoint_->OnTable(0, Table(1, TableOf(0)), t0_);
  endpoint_->OnTable(1, Table(1, TableOf(1)), t0_);
  expect_failed_at_2();

  // Realtime, on the clock (period 0.1 s).
  outbox_ = RecordingOutbox();
  Make(ProtocolMode::kRealtime, 0.5, /*fail_at=*/2);
  endpoint_->OnRepetition(Start(1), t0_);
  for (int i = 0; i < 2; ++i) endpoint_->OnInput(i, Bound(i, Input(1, 0, 0.5)), t0_);
  ASSERT_EQ(endpoint_->step(), 1);
  const std::size_t outputs = outbox_.outputs.size();
  endpoint_->OnTimer(t0_ + milliseconds(100));  // step 1
  ASSERT_EQ(endpoint_->step(), 2);
  ASSERT_EQ(outbox_.outputs.size(), outputs + 2);  // y(2)
  endpoint_->OnTimer(t0_ + milliseconds(400));  // steps 2, 3, 4 due: step 2 fails
  expect_failed_at_2();
  EXPECT_EQ(outbox_.outputs.size(), outputs + 2) << "no output after the failed step";
}

TEST_F(PlantModesTest, ARunOfAnotherModeIsRefusedInOneLine) {
  Make(ProtocolMode::kBatch, 0.0);
  endpoint_->OnRepetition(Start(1), t0_);  // opens the session
  repetition_t lockstep = Start(1);
  lockstep.mode = repetition_t::LOCKSTEP;
  endpoint_->OnRepetition(lockstep, t0_);
  EXPECT_NE(endpoint_->failure().find("lockstep mode, this plant p = 5 of T = 0.2 s in batch mode"),
            std::string::npos)
      << endpoint_->failure();
}

// Each stage takes only its own messages: a batch plant no per-sample input (collecting or
// playing), a realtime one no restart request and no table; each is counted and changes nothing
// that is played. (A batch plant delivering takes the next START: BatchTakesTheNextStart...)
TEST_F(PlantModesTest, EachStageTakesOnlyItsOwnMessages) {
  Make(ProtocolMode::kBatch, 0.5);  // period 0.1 s
  endpoint_->OnRepetition(Start(1), t0_);
  endpoint_->OnInput(0, Input(1, 0, 7.0), t0_);  // collecting
  EXPECT_EQ(endpoint_->ignored().out_of_range, 1);
  endpoint_->OnTable(0, Table(1, TableOf(0)), t0_);
  endpoint_->OnTable(1, Table(1, TableOf(1)), t0_);
  ASSERT_EQ(endpoint_->step(), 1);                // playing on the clock
  endpoint_->OnInput(0, Input(1, 0, 7.0), t0_);   // an earlier step: stale
  endpoint_->OnInput(1, Input(1, 3, 7.0), t0_);   // a later one: out of range
  EXPECT_EQ(endpoint_->ignored().stale, 1);
  EXPECT_EQ(endpoint_->ignored().out_of_range, 2);
  endpoint_->OnTimer(t0_ + milliseconds(400));
  ASSERT_EQ(outbox_.histories.size(), 2u);        // delivering
  EXPECT_EQ(LastHistory(0).input, TableOf(0));
  EXPECT_EQ(LastHistory(1).position, Truth({TableOf(0), TableOf(1)})[1]);
  endpoint_->OnRepetition(Start(3), t0_ + milliseconds(410));
  EXPECT_EQ(endpoint_->ignored().out_of_range, 3) << "START(3) while 1 is delivered";
  EXPECT_EQ(endpoint_->rep(), 1);

  Make(ProtocolMode::kRealtime, 0.5);
  endpoint_->OnRepetition(Start(1), t0_);
  endpoint_->OnTable(0, Table(1, TableOf(0)), t0_);
  EXPECT_EQ(endpoint_->ignored().out_of_range, 1) << "a table in realtime";
  axis_input_t restart = Bound(0, Input(1, 0, 0.0));
  restart.restart = 1;
  endpoint_->OnInput(0, restart, t0_);
  EXPECT_EQ(endpoint_->ignored().out_of_range, 2) << "a played repetition never runs again";
  EXPECT_EQ(endpoint_->restarts(), 0);
}

// A repetition after DONE starts from an empty tape: batch takes the new tables (not the old
// ones as duplicates), realtime counts its misses again from zero.
TEST_F(PlantModesTest, TheNextRepetitionStartsFromAnEmptyTape) {
  Make(ProtocolMode::kBatch, 0.0);
  for (int rep = 1; rep <= 2; ++rep) {
    endpoint_->OnRepetition(Start(rep), t0_);
    std::vector<double> u0 = TableOf(0), u1 = TableOf(1);
    for (double& u : u0) u *= rep;
    for (double& u : u1) u *= -rep;
    endpoint_->OnTable(0, Table(rep, u0), t0_);
    endpoint_->OnTable(1, Table(rep, u1), t0_);
    ASSERT_EQ(outbox_.histories.size(), 2u * rep);
    EXPECT_EQ(LastHistory(0).input, u0);
    EXPECT_EQ(LastHistory(1).position, Truth({u0, u1})[1]);
    endpoint_->OnInput(0, Bound(0, Input(rep, p_, 0.0)), t0_);
    endpoint_->OnInput(1, Bound(1, Input(rep, p_, 0.0)), t0_);
    ASSERT_EQ(endpoint_->state(), kDone);
  }
  EXPECT_EQ(endpoint_->ignored().total(), 0);

  outbox_ = RecordingOutbox{};
  Make(ProtocolMode::kRealtime, 0.5);  // period 0.1 s
  auto now = t0_;
  for (int rep = 1; rep <= 2; ++rep) {
    endpoint_->OnRepetition(Start(rep), now);
    endpoint_->OnInput(0, Bound(0, Input(rep, 0, 0.5)), now);
    endpoint_->OnInput(1, Bound(1, Input(rep, 0, 0.5)), now);
    ASSERT_EQ(endpoint_->step(), 1);
    // Axis 1 is silent for the rest: held at every step.
    for (int k = 1; k < p_; ++k) {
      endpoint_->OnInput(0, Bound(0, Input(rep, k, 0.5)), now + milliseconds(100 * k - 10));
      endpoint_->OnTimer(now + milliseconds(100 * k));
    }
    ASSERT_EQ(outbox_.histories.size(), 2u * rep);
    EXPECT_EQ(endpoint_->misses_this_repetition(), (std::vector<int>{0, p_ - 1}));
    EXPECT_EQ(LastHistory(1).held, (std::vector<int8_t>{0, 1, 1, 1, 1}));
    endpoint_->OnInput(0, Bound(0, Input(rep, p_, 0.0)), now + milliseconds(100 * p_));
    endpoint_->OnInput(1, Bound(1, Input(rep, p_, 0.0)), now + milliseconds(100 * p_));
    ASSERT_EQ(endpoint_->state(), kDone);
    now += seconds(1);
  }
  EXPECT_EQ(endpoint_->misses(), 2 * (p_ - 1));
}

TEST(PlantModesOptionsTest, RealtimeWithoutAClockIsAProgrammingError) {
  PlantEndpoint::Options options;
  options.mode = ProtocolMode::kRealtime;
  options.time_scale = 0.0;
  RecordingOutbox outbox;
  EXPECT_THROW(PlantEndpoint(MakePlant(Small()), outbox, options, {}), std::invalid_argument);
}

}  // namespace
}  // namespace dlc
