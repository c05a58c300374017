// RepetitionCoordinator driven message by message, and the whole lock-step protocol (plant,
// agents, coordinator endpoints, each on its own InMemoryBus and wired as the processes are)
// over an in-memory network that loses, duplicates and reorders messages: its record must equal
// the in-process study's bit for bit.
#include "coordinator/repetition_coordinator.h"

#include <deque>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "axis_agent/agent_endpoint.h"
#include "axis_agent/agent_store.h"
#include "cli/study.h"
#include "core/tracking_error.h"
#include "plant_server/plant_endpoint.h"
#include "protocol/outboxes.h"
#include "protocol/report_message.h"
#include "protocol/wiring.h"
#include "tests/test_support.h"
#include "transport/endpoint_driver.h"
#include "transport/in_memory_bus.h"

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

/// The plant's status for a run of `num_axes` axes, none of whose inputs was missed.
plant_status_t Status(int rep, int8_t state, int64_t session = kSession, int num_axes = 2) {
  plant_status_t m{};
  m.session = session;
  m.rep = rep;
  m.state = state;
  m.num_axes = num_axes;
  m.misses.assign(num_axes, 0);
  return m;
}

// A genuine report (its errors are those of its samples, as the coordinator checks) whose
// max|e| is exactly `max_abs_error`: y* = 0 and y(k) = −max_abs_error · k/p, so e(p) is it.
axis_report_t Report(int rep, int axis, double max_abs_error, int steps,
                     int64_t session = kSession) {
  AxisRepetitionReport r;
  r.rep = rep;
  r.axis = axis;
  r.desired = Eigen::VectorXd::Zero(steps + 1);
  r.output.resize(steps + 1);
  for (int k = 0; k <= steps; ++k) r.output(k) = -max_abs_error * (static_cast<double>(k) / steps);
  const ErrorNorms norms = ErrorNormsOf(TrackingError(r.desired, r.output));
  r.max_abs_error = norms.max_abs;
  r.rms_error = norms.rms;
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

TEST_F(CoordinatorTest, RecordsOnlyReportsWhoseErrorsAreThoseOfTheirOwnSamples) {
  auto c = Make(1);
  c->OnPlantStatus(Status(1, plant_status_t::DONE), t0_);
  const axis_report_t genuine = Report(1, 0, 0.5, 5);
  EXPECT_EQ(genuine.max_abs_error, 0.5);
  axis_report_t made_up = genuine;
  made_up.max_abs_error = 0.01;  // "converged", but the samples say 0.5
  c->OnReport(0, made_up, t0_);
  axis_report_t made_up_rms = genuine;
  made_up_rms.rms_error *= 0.5;
  c->OnReport(0, made_up_rms, t0_);
  axis_report_t nan = genuine;
  nan.output[2] = std::numeric_limits<double>::quiet_NaN();
  c->OnReport(0, nan, t0_);
  axis_report_t nan_errors = genuine;
  nan_errors.max_abs_error = nan_errors.rms_error = std::numeric_limits<double>::quiet_NaN();
  c->OnReport(0, nan_errors, t0_);
  axis_report_t infinite_input = genuine;
  infinite_input.input[0] = std::numeric_limits<double>::infinity();
  c->OnReport(0, infinite_input, t0_);
  EXPECT_EQ(c->ignored().rejected, 5);
  EXPECT_EQ(c->ignored().duplicate, 0) << "a refused report must leave the axis unreported";
  c->OnReport(0, genuine, t0_);
  c->OnReport(1, Report(1, 1, 0.25, 5), t0_);
  ASSERT_EQ(progress_.size(), 1u);
  EXPECT_EQ(progress_[0][0].max_abs_error, 0.5);
  EXPECT_EQ(progress_[0][0].rms_error, genuine.rms_error);
  EXPECT_EQ(c->ignored().rejected, 5);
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

AgentEndpoint::Options AgentOptions(const Scenario& scenario) {
  AgentEndpoint::Options options;
  options.sample_time = scenario.sample_time;
  return options;
}

/// One axis_agent process on the in-memory network: its bus, outbox, driver and endpoint, wired
/// as axis_agent's main wires them. Destroying it is a SIGKILL: what it did not save is lost.
struct AgentProcess {
  AgentProcess(InMemoryNetwork& net, const Scenario& scenario, int axis, const AgentStore* store)
      : bus(net, "axis_agent" + std::to_string(axis)),
        outbox(bus, axis),
        driver(bus),
        endpoint(MakeAxisLearner(scenario, axis), scenario.learning.output, outbox, store,
                 AgentOptions(scenario), bus.Now()) {
    WireAgent(driver, axis);
    driver.Attach(&endpoint);
  }
  InMemoryBus bus;
  BusAgentOutbox outbox;
  EndpointDriver<AgentEndpoint> driver;
  AgentEndpoint endpoint;
};

/// Runs the endpoints, each on its own InMemoryBus, over an InMemoryNetwork that loses,
/// duplicates and reorders (latency 10 µs to 3 ms) from `seed`. With kill_probability > 0, after
/// each delivery agent `victim` is, with that probability, destroyed (SIGKILL) and 30 ms later
/// replaced by a new process resuming from the same AgentStore folder; returns how often in
/// `kills`.
RunRecord RunOverNetwork(const Scenario& scenario, double drop, double duplicate, unsigned seed,
                         double kill_probability = 0.0, int* kills = nullptr) {
  InMemoryNetwork::Options link;
  link.drop = drop;
  link.duplicate = duplicate;
  link.min_latency = std::chrono::microseconds(10);
  link.max_latency = std::chrono::microseconds(3000);
  link.seed = seed;
  InMemoryNetwork net(link);
  std::mt19937 killer(seed + 1000);
  const int m = scenario.num_axes();
  const int victim = m - 1;
  const test::FreshDir dir("lockstep_protocol_" + std::to_string(seed));
  std::vector<std::unique_ptr<AgentStore>> stores;
  for (int i = 0; i < m; ++i) stores.push_back(std::make_unique<AgentStore>(dir.string(), i));

  InMemoryBus plant_bus(net, "plant_server");
  BusPlantOutbox plant_outbox(plant_bus, m);
  EndpointDriver<PlantEndpoint> plant_driver(plant_bus);
  WirePlant(plant_driver, m);
  PlantEndpoint plant(MakePlant(scenario), plant_outbox, PlantEndpoint::Options{}, net.now());
  plant_driver.Attach(&plant);

  std::vector<std::unique_ptr<AgentProcess>> agents;
  for (int i = 0; i < m; ++i) {
    agents.push_back(std::make_unique<AgentProcess>(net, scenario, i, stores[i].get()));
  }

  InMemoryBus coordinator_bus(net, "coordinator");
  BusCoordinatorOutbox coordinator_outbox(coordinator_bus);
  EndpointDriver<RepetitionCoordinator> coordinator_driver(coordinator_bus);
  WireCoordinator(coordinator_driver, m);
  RepetitionCoordinator::Run run{kSession, m, scenario.steps(), scenario.repetitions,
                                 scenario.tolerance, scenario.sample_time};
  RepetitionCoordinator coordinator(run, coordinator_outbox, RepetitionCoordinator::Options{}, {},
                                    net.now());
  coordinator_driver.Attach(&coordinator);

  if (kill_probability > 0) {
    net.SetAfterEachDelivery([&] {
      if (!agents[victim] || std::uniform_real_distribution<double>(0, 1)(killer) >= kill_probability) {
        return;
      }
      agents[victim].reset();  // killed now; up again 30 ms later with only what it saved
      if (kills != nullptr) ++*kills;
      net.ScheduleAt(net.now() + milliseconds(30), [&] {
        agents[victim] = std::make_unique<AgentProcess>(net, scenario, victim, stores[victim].get());
      });
    });
  }
  net.RunUntil([&] { return coordinator.finished() || !plant.failure().empty(); }, 10000000);
  EXPECT_TRUE(plant.failure().empty()) << plant.failure();
  EXPECT_TRUE(coordinator.finished());
  EXPECT_TRUE(coordinator.failure().empty()) << coordinator.failure();
  if (drop > 0) {
    EXPECT_GT(plant.retransmissions(), 0);
    EXPECT_GT(net.dropped(), 0);
  }
  if (duplicate > 0) {
    EXPECT_GT(plant.ignored().duplicate + plant.ignored().stale, 0);
  }
  RunRecord record;
  record.sample_time = scenario.sample_time;
  record.num_axes = m;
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
