// RepetitionCoordinator driven message by message, and the whole lock-step protocol (plant,
// agents, coordinator endpoints) over an in-memory network that loses, duplicates and reorders
// messages: its record must equal the in-process study's bit for bit.
#include "coordinator/repetition_coordinator.h"

#include <deque>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "axis_agent/agent_endpoint.h"
#include "axis_agent/report_message.h"
#include "axis_agent/agent_store.h"
#include "cli/study.h"
#include "plant_server/plant_endpoint.h"
#include "tests/test_support.h"

namespace dlc {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
using TimePoint = ProtocolClock::time_point;

constexpr int64_t kSession = 4242424242LL;
constexpr int8_t kStart = repetition_t::START;
constexpr int8_t kEnd = repetition_t::END;
constexpr int8_t kStop = repetition_t::STOP;

struct RecordingOutbox : RepetitionCoordinator::Outbox {
  std::vector<repetition_t> sent;
  void SendRepetition(const repetition_t& m) override { sent.push_back(m); }
};

plant_status_t Status(int rep, int8_t state, int64_t session = kSession) {
  plant_status_t m{};
  m.session = session;
  m.rep = rep;
  m.state = state;
  return m;
}

axis_report_t Report(int rep, int axis, double max_abs_error, int steps,
                     int64_t session = kSession) {
  AxisRepetitionReport r;
  r.rep = rep;
  r.axis = axis;
  r.max_abs_error = max_abs_error;
  r.rms_error = max_abs_error / 2;
  r.desired = Eigen::VectorXd::LinSpaced(steps + 1, 0, 1);
  r.output = r.desired * 0.5;
  r.input = Eigen::VectorXd::Constant(steps, axis + rep);
  return ToMessage(r, session);
}

class CoordinatorTest : public ::testing::Test {
 protected:
  std::unique_ptr<RepetitionCoordinator> Make(int repetitions, double tolerance = 0.0) {
    RepetitionCoordinator::Run run{kSession, 2, 5, repetitions, tolerance};
    RepetitionCoordinator::Options options;
    options.heartbeat = milliseconds(50);
    options.peer_timeout = seconds(10);
    options.stop_repeats = 3;
    return std::make_unique<RepetitionCoordinator>(
        run, outbox_, options,
        [this](const std::vector<AxisRepetitionReport>& r) { progress_.push_back(r); }, t0_);
  }
  RecordingOutbox outbox_;
  std::vector<std::vector<AxisRepetitionReport>> progress_;
  TimePoint t0_{};
};

TEST_F(CoordinatorTest, StartsEndsAndStopsRepetitionsCollectingEveryReport) {
  auto c = Make(2);
  ASSERT_EQ(outbox_.sent.size(), 1u);
  EXPECT_EQ(outbox_.sent[0].phase, kStart);
  EXPECT_EQ(outbox_.sent[0].rep, 1);
  EXPECT_EQ(outbox_.sent[0].steps, 5);
  c->OnTimer(t0_ + milliseconds(50));  // no status yet: START again
  ASSERT_EQ(outbox_.sent.size(), 2u);
  EXPECT_EQ(outbox_.sent[1].phase, kStart);
  c->OnPlantStatus(Status(1, plant_status_t::RUNNING), t0_ + milliseconds(60));
  EXPECT_EQ(c->phase(), RepetitionCoordinator::Phase::kRunning);
  c->OnPlantStatus(Status(1, plant_status_t::DONE), t0_ + milliseconds(70));
  EXPECT_EQ(c->phase(), RepetitionCoordinator::Phase::kEnding);
  EXPECT_EQ(outbox_.sent.back().phase, kEnd);
  c->OnReport(0, Report(1, 0, 0.5, 5), t0_ + milliseconds(80));
  c->OnReport(0, Report(1, 0, 0.5, 5), t0_ + milliseconds(80));  // duplicate
  EXPECT_EQ(c->rep(), 1);
  c->OnReport(1, Report(1, 1, 0.25, 5), t0_ + milliseconds(90));
  ASSERT_EQ(progress_.size(), 1u);
  EXPECT_EQ(progress_[0][1].max_abs_error, 0.25);
  EXPECT_EQ(c->rep(), 2);
  EXPECT_EQ(outbox_.sent.back().phase, kStart);
  EXPECT_EQ(outbox_.sent.back().rep, 2);
  c->OnPlantStatus(Status(1, plant_status_t::DONE), t0_ + milliseconds(95));  // stale
  EXPECT_EQ(c->phase(), RepetitionCoordinator::Phase::kStarting);
  c->OnPlantStatus(Status(2, plant_status_t::DONE), t0_ + milliseconds(100));
  c->OnReport(0, Report(2, 0, 0.1, 5), t0_ + milliseconds(110));
  c->OnReport(1, Report(2, 1, 0.1, 5), t0_ + milliseconds(110));
  EXPECT_EQ(c->phase(), RepetitionCoordinator::Phase::kStopping);
  EXPECT_EQ(outbox_.sent.back().phase, kStop);
  for (int i = 1; i <= 3; ++i) c->OnTimer(t0_ + milliseconds(110 + 50 * i));
  EXPECT_TRUE(c->finished());
  EXPECT_TRUE(c->failure().empty());
  int stops = 0;
  for (const repetition_t& m : outbox_.sent) stops += m.phase == kStop;
  EXPECT_EQ(stops, 3);
  ASSERT_EQ(c->repetitions().size(), 2u);
  EXPECT_EQ(c->repetitions()[1][0].input(0), 0.0 + 2);
  EXPECT_EQ(c->ignored().duplicate, 1);
  EXPECT_EQ(c->ignored().stale, 1);
}

TEST_F(CoordinatorTest, IgnoresForeignSessionsAndMalformedReports) {
  auto c = Make(1);
  c->OnPlantStatus(Status(1, plant_status_t::DONE, kSession + 1), t0_);
  EXPECT_EQ(c->phase(), RepetitionCoordinator::Phase::kStarting);
  c->OnPlantStatus(Status(1, plant_status_t::DONE), t0_);
  c->OnReport(0, Report(1, 0, 0.5, 5, kSession + 1), t0_);
  c->OnReport(0, Report(1, 0, 0.5, 4), t0_);  // wrong p
  c->OnReport(0, Report(1, 1, 0.5, 5), t0_);  // axis 1's report on axis 0's channel
  c->OnReport(0, Report(2, 0, 0.5, 5), t0_);  // a repetition not run yet
  EXPECT_TRUE(progress_.empty());
  EXPECT_EQ(c->ignored().foreign_session, 2);
  EXPECT_EQ(c->ignored().out_of_range, 3);
}

TEST_F(CoordinatorTest, StopsEarlyWhenEveryAxisIsBelowTheTolerance) {
  auto c = Make(10, 0.3);
  c->OnPlantStatus(Status(1, plant_status_t::DONE), t0_);
  c->OnReport(0, Report(1, 0, 0.2, 5), t0_);
  c->OnReport(1, Report(1, 1, 0.4, 5), t0_);
  EXPECT_EQ(c->phase(), RepetitionCoordinator::Phase::kStarting);
  c->OnPlantStatus(Status(2, plant_status_t::DONE), t0_);
  c->OnReport(0, Report(2, 0, 0.2, 5), t0_);
  c->OnReport(1, Report(2, 1, 0.29, 5), t0_);
  EXPECT_EQ(c->phase(), RepetitionCoordinator::Phase::kStopping);
  EXPECT_EQ(progress_.size(), 2u);
}

TEST_F(CoordinatorTest, SilentPeersEndItWithAnErrorNamingTheChannel) {
  auto c = Make(1);
  for (int i = 1; i <= 200 && !c->finished(); ++i) c->OnTimer(t0_ + milliseconds(50 * i));
  EXPECT_NE(c->failure().find("PLANT_STATUS"), std::string::npos) << c->failure();

  auto d = Make(1);
  d->OnPlantStatus(Status(1, plant_status_t::DONE), t0_);
  d->OnReport(0, Report(1, 0, 0.2, 5), t0_);
  for (int i = 1; i <= 200 && !d->finished(); ++i) d->OnTimer(t0_ + milliseconds(50 * i));
  EXPECT_NE(d->failure().find("AXIS1_REPORT"), std::string::npos) << d->failure();
}

TEST(ReportMessageTest, FromMessageInvertsToMessage) {
  AxisRepetitionReport r;
  r.rep = 7;
  r.axis = 1;
  r.max_abs_error = 0.125;
  r.rms_error = 0.0625;
  r.desired = Eigen::VectorXd::Random(4);
  r.output = Eigen::VectorXd::Random(4);
  r.input = Eigen::VectorXd::Random(3);
  const AxisRepetitionReport back = FromMessage(ToMessage(r, kSession));
  EXPECT_EQ(back.rep, 7);
  EXPECT_EQ(back.axis, 1);
  EXPECT_EQ(back.max_abs_error, r.max_abs_error);
  EXPECT_EQ(back.desired, r.desired);
  EXPECT_EQ(back.output, r.output);
  EXPECT_EQ(back.input, r.input);
}

// --- the three endpoints over an unreliable in-memory network ---------------------------------

/// Delivers messages after a random delay (so they are reordered), drops and duplicates some,
/// all from a fixed seed. Virtual time: nothing here sleeps.
class LossyNetwork {
 public:
  LossyNetwork(double drop, double duplicate, unsigned seed)
      : drop_(drop), duplicate_(duplicate), random_(seed) {}

  void Post(std::function<void(TimePoint)> deliver) {
    const int copies = Chance(duplicate_) ? 2 : 1;
    for (int c = 0; c < copies; ++c) {
      if (Chance(drop_)) continue;
      const auto delay = std::chrono::microseconds(std::uniform_int_distribution<int>(10, 3000)(random_));
      queue_.emplace(now_ + delay, deliver);
    }
  }
  bool empty() const { return queue_.empty(); }
  TimePoint next() const { return queue_.begin()->first; }
  TimePoint now() const { return now_; }
  void DeliverNext() {
    auto it = queue_.begin();
    now_ = it->first;
    auto deliver = std::move(it->second);
    queue_.erase(it);
    deliver(now_);
  }
  void AdvanceTo(TimePoint t) { now_ = std::max(now_, t); }

 private:
  bool Chance(double p) { return std::uniform_real_distribution<double>(0, 1)(random_) < p; }
  double drop_, duplicate_;
  std::mt19937 random_;
  TimePoint now_{};
  std::multimap<TimePoint, std::function<void(TimePoint)>> queue_;
};

struct Wiring : PlantEndpoint::Outbox, RepetitionCoordinator::Outbox {
  LossyNetwork* net;
  PlantEndpoint* plant = nullptr;
  std::vector<std::unique_ptr<AgentEndpoint>>* agents = nullptr;
  RepetitionCoordinator* coordinator = nullptr;

  std::vector<TimePoint> down_until;  // an agent being restarted hears nothing

  bool Up(int axis, TimePoint t) const { return t >= down_until[axis]; }
  void SendOutput(int axis, const axis_output_t& m) override {
    net->Post([this, axis, m](TimePoint t) {
      if (Up(axis, t)) (*agents)[axis]->OnOutput(m, t);
    });
  }
  void SendStatus(const plant_status_t& m) override {
    net->Post([this, m](TimePoint t) { coordinator->OnPlantStatus(m, t); });
  }
  void SendRepetition(const repetition_t& m) override {
    net->Post([this, m](TimePoint t) {
      plant->OnRepetition(m, t);
      for (size_t i = 0; i < agents->size(); ++i) {
        if (Up(static_cast<int>(i), t)) (*agents)[i]->OnRepetition(m, t);
      }
    });
  }
};

struct AgentWiring : AgentEndpoint::Outbox {
  int axis;
  Wiring* w;
  void SendInput(const axis_input_t& m) override {
    w->net->Post([this, m](TimePoint t) { w->plant->OnInput(axis, m, t); });
  }
  void SendReport(const axis_report_t& m) override {
    w->net->Post([this, m](TimePoint t) { w->coordinator->OnReport(axis, m, t); });
  }
};

/// Runs the endpoints over `LossyNetwork`. With kill_probability > 0, after each delivery agent
/// `victim` is, with that probability, destroyed (SIGKILL) and 30 ms later replaced by a new
/// endpoint resuming from the same AgentStore folder; returns how often in `kills`.
RunRecord RunOverNetwork(const Scenario& scenario, double drop, double duplicate, unsigned seed,
                         double kill_probability = 0.0, int* kills = nullptr) {
  LossyNetwork net(drop, duplicate, seed);
  std::mt19937 killer(seed + 1000);
  const int victim = scenario.num_axes() - 1;
  const test::FreshDir dir("lockstep_protocol_" + std::to_string(seed));
  std::vector<std::unique_ptr<AgentStore>> stores;
  for (int i = 0; i < scenario.num_axes(); ++i) {
    stores.push_back(std::make_unique<AgentStore>(dir.string(), i));
  }
  Wiring wiring;
  wiring.net = &net;
  wiring.down_until.assign(scenario.num_axes(), TimePoint{});
  std::vector<std::unique_ptr<AgentEndpoint>> agents;
  std::vector<std::unique_ptr<AgentWiring>> agent_wiring;
  PlantEndpoint plant(MakePlant(scenario), wiring, PlantEndpoint::Options{}, net.now());
  for (int i = 0; i < scenario.num_axes(); ++i) {
    agent_wiring.push_back(std::make_unique<AgentWiring>());
    agent_wiring.back()->axis = i;
    agent_wiring.back()->w = &wiring;
    agents.push_back(std::make_unique<AgentEndpoint>(
        MakeAxisLearner(scenario, i), scenario.learning.output, *agent_wiring.back(),
        stores[i].get(), AgentEndpoint::Options{}, net.now()));
  }
  wiring.plant = &plant;
  wiring.agents = &agents;
  RepetitionCoordinator::Run run{kSession, scenario.num_axes(), scenario.steps(),
                                 scenario.repetitions, scenario.tolerance};
  RepetitionCoordinator coordinator(run, wiring, RepetitionCoordinator::Options{}, {}, net.now());
  wiring.coordinator = &coordinator;

  // Events in time order: deliveries, and each endpoint's timer at its deadline.
  for (long events = 0; !coordinator.finished() && events < 10000000; ++events) {
    TimePoint timer = std::min(plant.next_deadline(), coordinator.next_deadline());
    for (auto& a : agents) timer = std::min(timer, a->next_deadline());
    if (!net.empty() && net.next() <= timer) {
      net.DeliverNext();
      if (kill_probability > 0 && net.now() >= wiring.down_until[victim] &&
          std::uniform_real_distribution<double>(0, 1)(killer) < kill_probability) {
        // Killed now; the restarted process is up 30 ms later with only what it saved.
        wiring.down_until[victim] = net.now() + milliseconds(30);
        agents[victim] = std::make_unique<AgentEndpoint>(
            MakeAxisLearner(scenario, victim), scenario.learning.output,
            *agent_wiring[victim], stores[victim].get(), AgentEndpoint::Options{},
            wiring.down_until[victim]);
        if (kills != nullptr) ++*kills;
      }
    } else {
      net.AdvanceTo(timer);
      plant.OnTimer(net.now());
      coordinator.OnTimer(net.now());
      for (auto& a : agents) a->OnTimer(net.now());
    }
    EXPECT_TRUE(plant.failure().empty()) << plant.failure();
    if (!plant.failure().empty()) break;
  }
  EXPECT_TRUE(coordinator.finished());
  EXPECT_TRUE(coordinator.failure().empty()) << coordinator.failure();
  if (drop > 0) {
    EXPECT_GT(plant.retransmissions(), 0);
  }
  if (duplicate > 0) {
    EXPECT_GT(plant.ignored().duplicate + plant.ignored().stale, 0);
  }
  RunRecord record;
  record.sample_time = scenario.sample_time;
  record.num_axes = scenario.num_axes();
  record.repetitions = coordinator.repetitions();
  return record;
}

void ExpectSameRecord(const RunRecord& got, const RunRecord& want) {
  ASSERT_EQ(got.repetitions.size(), want.repetitions.size());
  for (size_t j = 0; j < want.repetitions.size(); ++j) {
    for (size_t i = 0; i < want.repetitions[j].size(); ++i) {
      const AxisRepetitionReport& a = got.repetitions[j][i];
      const AxisRepetitionReport& b = want.repetitions[j][i];
      EXPECT_EQ(a.rep, b.rep);
      EXPECT_EQ(a.max_abs_error, b.max_abs_error) << "rep " << j + 1 << " axis " << i;
      EXPECT_EQ(a.rms_error, b.rms_error);
      EXPECT_EQ(a.output, b.output);
      EXPECT_EQ(a.input, b.input);
    }
  }
}

Scenario Example1(int repetitions) {
  Scenario s = LoadScenario(DLC_SOURCE_DIR "/scenarios/example1.yaml",
                            {"plant.coupling=5", "repetitions=" + std::to_string(repetitions),
                             "plots.repetitions=[1]"});
  ResolveInputInfluences(s, *MakePlant(s));
  return s;
}

TEST(LockStepProtocolTest, OverAPerfectNetworkItEqualsTheInProcessStudy) {
  const Scenario scenario = Example1(8);
  ExpectSameRecord(RunOverNetwork(scenario, 0.0, 0.0, 1), RunInProcessStudy(scenario));
}

TEST(LockStepProtocolTest, LossDuplicationAndReorderingDoNotChangeTheResult) {
  const Scenario scenario = Example1(8);
  const RunRecord truth = RunInProcessStudy(scenario);
  for (unsigned seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    ExpectSameRecord(RunOverNetwork(scenario, 0.2, 0.2, seed), truth);
  }
}

}  // namespace
}  // namespace dlc

namespace dlc {
namespace {

TEST(LockStepProtocolTest, AnAgentKilledAndRestartedAnywhereGivesTheSameResult) {
  const Scenario scenario = Example1(8);
  const RunRecord truth = RunInProcessStudy(scenario);
  int kills = 0;
  for (unsigned seed : {11u, 12u, 13u, 14u}) {
    SCOPED_TRACE(seed);
    ExpectSameRecord(RunOverNetwork(scenario, 0.05, 0.05, seed, 0.01, &kills), truth);
  }
  EXPECT_GT(kills, 20) << "too few restarts to mean anything";
  std::cout << "agent restarts: " << kills << std::endl;
}

}  // namespace
}  // namespace dlc

namespace dlc {
namespace {

TEST(LockStepProtocolTest, TheNonlinearRobotOverALossyNetworkEqualsTheInProcessStudy) {
  Scenario scenario = LoadScenario(DLC_SOURCE_DIR "/scenarios/example2.yaml",
                                   {"repetitions=4", "plots.repetitions=[1]"});
  ResolveInputInfluences(scenario, *MakePlant(scenario));
  ExpectSameRecord(RunOverNetwork(scenario, 0.2, 0.2, 7, 0.02), RunInProcessStudy(scenario));
}

}  // namespace
}  // namespace dlc
