// RepetitionCoordinator driven message by message, and the whole lock-step protocol (plant,
// agents, coordinator endpoints, each on its own InMemoryBus and wired as the processes are)
// over an in-memory network that loses, duplicates and reorders messages: its record must equal
// the in-process study's bit for bit.
#include "coordinator/repetition_coordinator.h"

#include <deque>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "axis_agent/agent_endpoint.h"
#include "dlc/learning/agent_store.h"
#include "dlc/study/study.h"
#include "dlc/common/input_digest.h"
#include "dlc/common/tracking_error.h"
#include "plant_server/plant_endpoint.h"
#include "dlc/protocol/outboxes.h"
#include "dlc/protocol/refusal.h"
#include "dlc/protocol/report_message.h"
#include "dlc/protocol/wiring.h"
#include "tests/support/network_run.h"
#include "tests/support/test_support.h"
#include "dlc/transport/endpoint_driver.h"
#include "dlc/transport/in_memory_bus.h"

namespace dlc {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
using TimePoint = ProtocolClock::time_point;

constexpr int64_t kSession = 4242424242LL;
constexpr int8_t kStart = repetition_t::START;
constexpr int8_t kEnd = repetition_t::END;
constexpr int8_t kStop = repetition_t::STOP;
constexpr int8_t kAbort = repetition_t::ABORT;

struct RecordingOutbox : RepetitionCoordinator::Outbox {
  std::vector<repetition_t> sent;
  void SendRepetition(const repetition_t& m) override { sent.push_back(m); }
};

/// The inputs Report() says axis `axis` got in repetition `rep` of p = `steps`.
Eigen::VectorXd ReportedInput(int rep, int axis, int steps) {
  return Eigen::VectorXd::Constant(steps, axis + rep);
}

/// The plant's status for a run of `num_axes` axes and p = 5, none of whose inputs was missed;
/// a DONE carries the plant's record of the inputs Report() says.
plant_status_t Status(int rep, int8_t state, int64_t session = kSession, int num_axes = 2) {
  plant_status_t m{};
  m.session = session;
  m.rep = rep;
  m.state = state;
  m.num_axes = num_axes;
  m.misses.assign(num_axes, 0);
  m.applied_digest.assign(num_axes, 0);
  if (state == plant_status_t::DONE) {
    for (int i = 0; i < num_axes; ++i) {
      m.applied_digest[i] = static_cast<int64_t>(InputDigest::Of(ReportedInput(rep, i, 5)));
    }
  }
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
  r.input = ReportedInput(rep, axis, steps);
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

// Batch (docs/protocol.md §5.1, §5.3, §5.4): the agents report as they learn, maybe before the
// plant's DONE; no END is needed when every report comes; the journal waits for the next
// START; END (and START, for a restarted plant) goes only for a missing report.
TEST_F(CoordinatorTest, BatchTakesReportsHeardBeforeDoneAndStartsTheNextWithoutEnd) {
  RepetitionCoordinator::Run run;
  run.session = kSession;
  run.num_axes = 2;
  run.steps = 5;
  run.repetitions = 2;
  run.mode = ProtocolMode::kBatch;
  RepetitionCoordinator::Options options;
  options.stop_repeats = 3;
  // What was last published when each hook ran: (phase, rep).
  std::vector<std::pair<int8_t, int>> last_sent_before_next, last_sent_when_recorded;
  options.before_end_or_next_start = [&] {
    last_sent_before_next.emplace_back(outbox_.sent.back().phase, outbox_.sent.back().rep);
  };
  RepetitionCoordinator c(
      run, outbox_, options,
      [&](const std::vector<AxisRepetitionReport>& r) {
        progress_.push_back(r);
        last_sent_when_recorded.emplace_back(outbox_.sent.back().phase, outbox_.sent.back().rep);
      },
      t0_);
  c.OnPlantStatus(Status(1, plant_status_t::RUNNING), t0_);
  axis_report_t forged = Report(1, 1, 0.5, 5);
  forged.input[0] += 1.0;  // not what the plant applied
  c.OnReport(1, forged, t0_);
  c.OnReport(0, Report(1, 0, 0.5, 5), t0_);
  c.OnReport(1, Report(1, 1, 0.25, 5), t0_);
  EXPECT_TRUE(progress_.empty()) << "checked only against DONE's digests";
  EXPECT_EQ(c.phase(), RepetitionCoordinator::Phase::kRunning);
  c.OnPlantStatus(Status(1, plant_status_t::DONE), t0_);
  ASSERT_EQ(progress_.size(), 1u);
  EXPECT_EQ(progress_[0][1].max_abs_error, 0.25);
  EXPECT_EQ(c.ignored().rejected, 1) << "the forged one";
  EXPECT_EQ(c.rep(), 2);
  EXPECT_EQ(c.phase(), RepetitionCoordinator::Phase::kStarting);
  for (const repetition_t& m : outbox_.sent) EXPECT_NE(m.phase, kEnd) << "no END needed";
  EXPECT_EQ(outbox_.sent.back().phase, kStart);
  EXPECT_EQ(outbox_.sent.back().rep, 2);
  // Recording 1 (the journal) is off the critical path: START(2) went first, and just
  // before it what must be complete by then (the coordinator's record of the one before).
  EXPECT_EQ(last_sent_before_next, (std::vector<std::pair<int8_t, int>>{{kStart, 1}}));
  EXPECT_EQ(last_sent_when_recorded, (std::vector<std::pair<int8_t, int>>{{kStart, 2}}));

  // Repetition 2: DONE, one report lost. Nothing at once; at the heartbeat START(2) and END(2).
  c.OnPlantStatus(Status(2, plant_status_t::DONE), t0_ + milliseconds(10));
  c.OnReport(0, Report(2, 0, 0.1, 5), t0_ + milliseconds(11));
  const std::size_t sent = outbox_.sent.size();
  c.OnTimer(t0_ + milliseconds(45));
  EXPECT_EQ(outbox_.sent.size(), sent);
  c.OnTimer(t0_ + milliseconds(61));
  ASSERT_EQ(outbox_.sent.size(), sent + 2);
  EXPECT_EQ(outbox_.sent[sent].phase, kStart);
  EXPECT_EQ(outbox_.sent[sent + 1].phase, kEnd);
  EXPECT_EQ(outbox_.sent[sent + 1].rep, 2);
  c.OnReport(1, Report(2, 1, 0.1, 5), t0_ + milliseconds(70));
  ASSERT_EQ(progress_.size(), 2u);
  EXPECT_EQ(c.phase(), RepetitionCoordinator::Phase::kStopping);
  EXPECT_EQ(last_sent_before_next,
            (std::vector<std::pair<int8_t, int>>{{kStart, 1}, {kStart, 2}, {kEnd, 2}}))
      << "before END(2) and before STOP";
  EXPECT_EQ(last_sent_when_recorded,
            (std::vector<std::pair<int8_t, int>>{{kStart, 2}, {kStop, 2}}));
}

// Lock-step agents learn at END: the record of the repetition before (on the coordinator's
// recording thread) is awaited before every END, as before every next START and the STOP, so
// that no agent learns two repetitions past the journal (docs/protocol.md §5.4).
TEST_F(CoordinatorTest, TheRecordIsAwaitedBeforeEveryEndAndEveryNextStart) {
  RepetitionCoordinator::Run run{kSession, 2, 5, 2, 0.0};
  RepetitionCoordinator::Options options;
  options.stop_repeats = 3;
  std::size_t awaited_at = 0;  // outbox_.sent.size() at the last await
  int awaits = 0;
  options.before_end_or_next_start = [&] {
    awaited_at = outbox_.sent.size();
    ++awaits;
  };
  const auto awaited_just_before_last_sent = [&] { return awaited_at + 1 == outbox_.sent.size(); };
  RepetitionCoordinator c(run, outbox_, options,
                          [this](const std::vector<AxisRepetitionReport>& r) {
                            progress_.push_back(r);
                          },
                          t0_);
  EXPECT_EQ(awaits, 0) << "START(1) follows no repetition";
  for (int rep = 1; rep <= 2; ++rep) {
    c.OnPlantStatus(Status(rep, plant_status_t::DONE), t0_);
    ASSERT_EQ(outbox_.sent.back().phase, kEnd);
    EXPECT_TRUE(awaited_just_before_last_sent()) << "END(" << rep << ")";
    c.OnTimer(t0_ + milliseconds(60 * rep));
    ASSERT_EQ(outbox_.sent.back().phase, kEnd) << "the heartbeat's END";
    EXPECT_TRUE(awaited_just_before_last_sent());
    c.OnReport(0, Report(rep, 0, 0.5, 5), t0_);
    c.OnReport(1, Report(rep, 1, 0.5, 5), t0_);
    ASSERT_EQ(outbox_.sent.back().phase, rep == 1 ? kStart : kStop);
    EXPECT_TRUE(awaited_just_before_last_sent()) << "the next START or the STOP";
  }
  EXPECT_EQ(awaits, 6);
}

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
  EXPECT_EQ(c->ignored().rejected, 2);
  EXPECT_EQ(c->ignored().duplicate, 0) << "a refused report must leave the axis unreported";
  c->OnReport(0, genuine, t0_);
  c->OnReport(1, Report(1, 1, 0.25, 5), t0_);
  ASSERT_EQ(progress_.size(), 1u);
  EXPECT_EQ(progress_[0][0].max_abs_error, 0.5);
  EXPECT_EQ(progress_[0][0].rms_error, genuine.rms_error);
  EXPECT_EQ(c->ignored().rejected, 2);
}

// Learning that ran past what a double holds (the issue: axes.0.gain=1e6 was counted as
// `rejected 200`, then blamed on a dead agent): the first such report stops the run, the
// repetitions before it kept, and the failure names the repetition, the axis and the fix.
TEST_F(CoordinatorTest, AReportWithANumberThatIsNotFiniteStopsTheRunAtOnce) {
  const auto nan_output = [](axis_report_t r) {
    r.output[2] = std::numeric_limits<double>::quiet_NaN();
    return r;
  };
  const auto infinite_errors = [](axis_report_t r) {
    r.max_abs_error = r.rms_error = std::numeric_limits<double>::infinity();
    return r;
  };
  const auto infinite_input = [](axis_report_t r) {
    r.input[0] = std::numeric_limits<double>::infinity();
    return r;
  };
  for (const auto& [spoil, what] :
       std::vector<std::pair<std::function<axis_report_t(axis_report_t)>, std::string>>{
           {nan_output, "y(2) nan is not finite"},
           {infinite_errors, "max|e| inf is not finite"},
           {infinite_input, "u(0) inf is not finite"}}) {
    outbox_.sent.clear();
    progress_.clear();
    auto c = Make(3);
    c->OnPlantStatus(Status(1, plant_status_t::DONE), t0_);
    c->OnReport(0, Report(1, 0, 0.5, 5), t0_);
    c->OnReport(1, Report(1, 1, 0.5, 5), t0_);
    c->OnPlantStatus(Status(2, plant_status_t::DONE), t0_);
    c->OnReport(1, spoil(Report(2, 1, 0.5, 5)), t0_);
    EXPECT_EQ(c->phase(), RepetitionCoordinator::Phase::kStopping) << what;
    EXPECT_EQ(outbox_.sent.back().phase, kStop) << "at once, not after a timeout";
    EXPECT_EQ(c->failure(), "") << "failed once the STOPs are out";
    for (int i = 1; i <= 3; ++i) c->OnTimer(t0_ + milliseconds(50 * i));
    ASSERT_TRUE(c->finished());
    EXPECT_EQ(c->failure(), "coordinator: stopped at repetition 2, axis 1: " + what +
                                ": learning runs away (dlc analyze says whether it converges); "
                                "lower learning.eigenvalue or the gain, and set "
                                "limits.max_error to stop such a run before it overflows (the "
                                "report of axis_agent 1 on AXIS1_REPORT carries it)");
    ASSERT_EQ(c->repetitions().size(), 1u) << "the repetitions before it, all finite";
    EXPECT_EQ(progress_.size(), 1u);
  }
}

TEST_F(CoordinatorTest, RecordsAReportsMissesOnlyWhenThePlantCountedThem) {
  auto c = Make(1);
  plant_status_t done = Status(1, plant_status_t::DONE);
  done.misses = {0, 2};  // the plant held two of axis 1's inputs
  c->OnPlantStatus(done, t0_);
  c->OnReport(0, Report(1, 0, 0.5, 5), t0_);
  axis_report_t none_held = Report(1, 1, 0.25, 5);
  c->OnReport(1, none_held, t0_);
  axis_report_t three_held = none_held;
  three_held.held = {1, 1, 1, 0, 0};
  c->OnReport(1, three_held, t0_);
  EXPECT_EQ(c->ignored().rejected, 2) << "held inputs the plant did not count";
  ASSERT_TRUE(progress_.empty());
  axis_report_t two_held = none_held;
  two_held.held = {0, 1, 0, 1, 0};
  c->OnReport(1, two_held, t0_);
  ASSERT_EQ(progress_.size(), 1u);
  EXPECT_EQ(progress_[0][0].misses(), 0);
  EXPECT_EQ(progress_[0][1].misses(), 2);
  EXPECT_EQ(progress_[0][1].held, (std::vector<std::int8_t>{0, 1, 0, 1, 0}));
}

TEST_F(CoordinatorTest, RefusesAReportWhoseInputsAreNotThoseThePlantApplied) {
  auto c = Make(1);
  c->OnPlantStatus(Status(1, plant_status_t::DONE), t0_);
  c->OnReport(0, Report(1, 0, 0.5, 5), t0_);
  axis_report_t unlike = Report(1, 1, 0.25, 5);
  unlike.input[3] = std::nextafter(unlike.input[3], 1e9);  // one bit off the plant's record
  c->OnReport(1, unlike, t0_);
  EXPECT_EQ(c->ignored().rejected, 1);
  EXPECT_TRUE(progress_.empty()) << "written as a result";
  // Never recorded: the coordinator waits for a report it can check, then says why it failed.
  c->OnTimer(t0_ + seconds(11));
  EXPECT_NE(c->failure().find("AXIS1_REPORT"), std::string::npos) << c->failure();
  EXPECT_NE(c->failure().find("not those the plant applied"), std::string::npos) << c->failure();
}

TEST_F(CoordinatorTest, KeepsWholeOnlyTheFirstThePlottedAndTheLatestRepetitions) {
  RepetitionCoordinator::Run run{kSession, 2, 5, 6, 0.0};
  RepetitionCoordinator::Options options;
  options.whole_repetitions = std::vector<int>{3};
  std::vector<std::vector<AxisRepetitionReport>> seen;  // as persisted, before any slimming
  RepetitionCoordinator c(
      run, outbox_, options,
      [&](const std::vector<AxisRepetitionReport>& r) { seen.push_back(r); }, t0_);
  for (int rep = 1; rep <= 6; ++rep) {
    c.OnPlantStatus(Status(rep, plant_status_t::DONE), t0_);
    c.OnReport(0, Report(rep, 0, 0.5 / rep, 5), t0_);
    c.OnReport(1, Report(rep, 1, 0.25 / rep, 5), t0_);
  }
  ASSERT_EQ(c.repetitions().size(), 6u);
  for (int rep = 1; rep <= 6; ++rep) {
    for (int axis = 0; axis < 2; ++axis) {
      const AxisRepetitionReport& kept = c.repetitions()[rep - 1][axis];
      const AxisRepetitionReport& whole = seen[rep - 1][axis];
      EXPECT_EQ(whole.output.size(), 6) << "the callback got it whole";
      EXPECT_EQ(kept.max_abs_error, whole.max_abs_error);
      EXPECT_EQ(kept.rms_error, whole.rms_error);
      EXPECT_EQ(kept.rep, rep);
      const bool plotted = rep == 1 || rep == 3 || rep == 6;
      EXPECT_EQ(kept.output.size(), plotted ? 6 : 0) << "rep " << rep;
      if (plotted) EXPECT_EQ(kept.output, whole.output);
    }
  }
}

TEST_F(CoordinatorTest, AnnouncesTheRunsModeInEveryRepetitionMessage) {
  RepetitionCoordinator::Run run{kSession, 2, 5, 1, 0.0, 0.02, ProtocolMode::kRealtime};
  RepetitionCoordinator c(run, outbox_, RepetitionCoordinator::Options{}, {}, t0_);
  ASSERT_FALSE(outbox_.sent.empty());
  EXPECT_EQ(outbox_.sent.back().mode, int8_t{repetition_t::REALTIME});
  EXPECT_EQ(outbox_.sent.back().sample_time, 0.02);
}

TEST_F(CoordinatorTest, ARepetitionBeyondTheLimitsStopsTheRunAndThenFails) {
  RepetitionCoordinator::Run run{kSession, 2, 5, 10, 0.0, 0.02, ProtocolMode::kLockstep,
                                 RunLimits{0.4, 0.0}};
  RepetitionCoordinator::Options options;
  options.stop_repeats = 2;
  RepetitionCoordinator c(run, outbox_, options, {}, t0_);
  c.OnPlantStatus(Status(1, plant_status_t::DONE), t0_);
  c.OnReport(0, Report(1, 0, 0.3, 5), t0_);
  c.OnReport(1, Report(1, 1, 0.5, 5), t0_);  // beyond 0.4
  EXPECT_EQ(outbox_.sent.back().phase, kStop) << "every process is told to stop";
  EXPECT_FALSE(c.finished()) << "the STOPs go out first";
  for (int i = 1; i <= 5 && !c.finished(); ++i) c.OnTimer(t0_ + milliseconds(50 * i));
  ASSERT_TRUE(c.finished());
  EXPECT_NE(c.failure().find("repetition 1, axis 1: max|e| 0.5 is beyond limits.max_error 0.4"),
            std::string::npos)
      << c.failure();
  EXPECT_EQ(c.repetitions().size(), 1u) << "the repetition beyond is recorded";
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

// issue 16: a refused run used to end here only after the peer timeout, blaming the plant.
TEST_F(CoordinatorTest, AnAgentsRefusalEndsTheRunAtOnceNamingItAndAbortsEveryProcess) {
  auto c = Make(3);
  c->OnPlantStatus(Status(1, plant_status_t::RUNNING), t0_);
  c->OnReport(1, RefusalReport(kSession + 1, 1, 51), t0_);
  EXPECT_FALSE(c->finished()) << "another session's refusal is not ours";
  c->OnReport(0, RefusalReport(kSession, 1, 51), t0_);
  EXPECT_FALSE(c->finished()) << "axis 1's refusal on axis 0's channel is malformed";
  c->OnReport(1, RefusalReport(kSession, 1, 51), t0_ + milliseconds(600));
  EXPECT_EQ(c->failure(),
            "coordinator: axis_agent 1 refused the run at repetition 1 and quit: its --memory "
            "folder has learned 51 repetitions: it is another run's memory; give that agent a "
            "fresh --memory folder (or delete it) and start the run again");
  ASSERT_GE(outbox_.sent.size(), static_cast<std::size_t>(kRefusalCopies));
  for (std::size_t i = outbox_.sent.size() - kRefusalCopies; i < outbox_.sent.size(); ++i) {
    EXPECT_EQ(outbox_.sent[i].phase, kAbort);
    EXPECT_EQ(outbox_.sent[i].session, kSession);
    EXPECT_EQ(outbox_.sent[i].rep, 1);
  }
  // Why, from how much the agent learned while repetition 3 runs: 2 or 3 fit the run.
  EXPECT_NE(DescribeAgentRefusal(0, 0, 3).find("it lost what it learned"), std::string::npos);
  EXPECT_NE(DescribeAgentRefusal(0, 2, 3).find("another split"), std::string::npos);
  EXPECT_NE(DescribeAgentRefusal(0, 3, 3).find("another split"), std::string::npos);
  EXPECT_NE(DescribeAgentRefusal(0, 4, 3).find("another run's memory"), std::string::npos);
}

// An agent whose memory was written in another session says so: the coordinator names that
// session whatever the count (1 learned at repetition 1 fits the run by count alone).
TEST_F(CoordinatorTest, AnAgentsRefusalOfAnotherRunsMemoryNamesBothSessions) {
  constexpr int64_t kOther = std::numeric_limits<int64_t>::max() - 6;  // its 64 bits all kept
  auto c = Make(3);
  c->OnPlantStatus(Status(1, plant_status_t::RUNNING), t0_);
  c->OnReport(1, RefusalReport(kSession, 1, 1, kOther), t0_);
  EXPECT_EQ(c->failure(),
            "coordinator: axis_agent 1 refused the run at repetition 1 and quit: its --memory "
            "folder has learned 1 repetition: it is another run's memory (session " +
                std::to_string(kOther) + ", this run is session " + std::to_string(kSession) +
                "); give that agent a fresh --memory folder, or continue that run (dlc launch "
                "--resume, or every process with --session " + std::to_string(kOther) + ")");
  for (const int64_t session : {int64_t{1}, int64_t{0x100000000}, kOther}) {
    EXPECT_EQ(RefusedMemorySession(RefusalReport(kSession, 0, 2, session)), session);
  }
  EXPECT_EQ(RefusedMemorySession(RefusalReport(kSession, 0, 2)), 0) << "no session: none";
}

TEST_F(CoordinatorTest, ThePlantsRefusalEndsTheRunAtOnceNamingIt) {
  auto c = Make(3);
  c->OnPlantStatus(Status(1, plant_status_t::REFUSED), t0_ + milliseconds(500));
  EXPECT_NE(c->failure().find("coordinator: plant_server refused the run at repetition 1 and "
                              "quit: its file is of another split (its p, T or protocol.mode "
                              "differ from this coordinator's p = 5, T = 0 s, lockstep)"),
            std::string::npos)
      << c->failure();
  EXPECT_EQ(outbox_.sent.back().phase, kAbort);
}

TEST_F(CoordinatorTest, ThePlantsFailureEndsTheRunAtOnceNamingWhereKeepingTheRepetitionsDone) {
  auto c = Make(3);
  c->OnPlantStatus(Status(1, plant_status_t::DONE), t0_);
  c->OnReport(0, Report(1, 0, 0.5, 5), t0_);
  c->OnReport(1, Report(1, 1, 0.3, 5), t0_);
  ASSERT_EQ(c->rep(), 2);  // repetition 1 recorded
  plant_status_t failed = Status(2, plant_status_t::FAILED);
  failed.step = 3;
  c->OnPlantStatus(failed, t0_ + milliseconds(30));
  EXPECT_EQ(c->phase(), RepetitionCoordinator::Phase::kFailed);
  EXPECT_NE(c->failure().find("coordinator: plant_server stopped the run at repetition 2, "
                              "sample 3: its plant cannot go on"),
            std::string::npos)
      << c->failure();
  EXPECT_EQ(outbox_.sent.back().phase, kAbort);
  EXPECT_EQ(c->repetitions().size(), 1u);  // repetition 1 kept
  EXPECT_TRUE(c->plant_failed());  // main() then says what to change, not --resume
}

// The coordinator's state machine (docs/architecture.md#the-coordinators-state-machine): the
// table of its transitions against the one drawn there.
TEST(CoordinatorPhaseTableTest, IsTheOneDrawnInTheArchitecture) {
  using Phase = RepetitionCoordinator::Phase;
  const std::set<std::pair<Phase, Phase>> drawn = {
      {Phase::kStarting, Phase::kRunning},  {Phase::kStarting, Phase::kFailed},
      {Phase::kRunning, Phase::kEnding},    {Phase::kRunning, Phase::kFailed},
      {Phase::kEnding, Phase::kStarting},   {Phase::kEnding, Phase::kStopping},
      {Phase::kEnding, Phase::kFailed},     {Phase::kStopping, Phase::kFinished},
      {Phase::kStopping, Phase::kFailed},
  };
  const Phase phases[] = {Phase::kStarting, Phase::kRunning,  Phase::kEnding,
                          Phase::kStopping, Phase::kFinished, Phase::kFailed};
  for (Phase from : phases) {
    for (Phase to : phases) {
      EXPECT_EQ(RepetitionCoordinator::MayFollow(from, to), drawn.count({from, to}) == 1)
          << static_cast<int>(from) << " -> " << static_cast<int>(to);
    }
  }
}

// A failure is a phase of its own, apart from a run that ended on its own terms (which the
// coordinator's main completes the journal of), even one a limit stopped.
TEST_F(CoordinatorTest, AFailedRunIsInPhaseFailedAndSaysNothingMore) {
  auto silent = Make(2);
  for (int i = 1; i <= 200 && !silent->finished(); ++i) {
    silent->OnTimer(t0_ + milliseconds(50 * i));
  }
  EXPECT_EQ(silent->phase(), RepetitionCoordinator::Phase::kFailed);
  const std::size_t sent = outbox_.sent.size();
  silent->OnTimer(t0_ + seconds(20));
  silent->OnPlantStatus(Status(1, plant_status_t::DONE), t0_ + seconds(20));
  EXPECT_EQ(outbox_.sent.size(), sent) << "a failed coordinator publishes nothing more";
  EXPECT_EQ(silent->phase(), RepetitionCoordinator::Phase::kFailed);

  // STOPPING -> FAILED: the plant refuses the run while the STOPs go out.
  auto stopping = Make(1);
  stopping->OnPlantStatus(Status(1, plant_status_t::DONE), t0_);
  stopping->OnReport(0, Report(1, 0, 0.2, 5), t0_);
  stopping->OnReport(1, Report(1, 1, 0.2, 5), t0_);
  ASSERT_EQ(stopping->phase(), RepetitionCoordinator::Phase::kStopping);
  stopping->OnPlantStatus(Status(1, plant_status_t::REFUSED), t0_ + milliseconds(10));
  EXPECT_EQ(stopping->phase(), RepetitionCoordinator::Phase::kFailed);
  EXPECT_EQ(outbox_.sent.back().phase, kAbort);
  EXPECT_NE(stopping->failure().find("plant_server refused the run"), std::string::npos);
  EXPECT_FALSE(stopping->plant_failed());  // a refusal is not the plant failing

  // A limit: STOPPING, then FINISHED with the failure said.
  RepetitionCoordinator::Run run{kSession, 2, 5, 10, 0.0, 0.02, ProtocolMode::kLockstep,
                                 RunLimits{0.4, 0.0}};
  RepetitionCoordinator::Options options;
  options.stop_repeats = 2;
  RepetitionCoordinator limited(run, outbox_, options, {}, t0_);
  limited.OnPlantStatus(Status(1, plant_status_t::DONE), t0_);
  limited.OnReport(0, Report(1, 0, 0.5, 5), t0_);
  limited.OnReport(1, Report(1, 1, 0.3, 5), t0_);
  for (int i = 1; i <= 5 && !limited.finished(); ++i) limited.OnTimer(t0_ + milliseconds(50 * i));
  EXPECT_EQ(limited.phase(), RepetitionCoordinator::Phase::kFinished);
  EXPECT_FALSE(limited.failure().empty());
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

// --- the three endpoints over an unreliable in-memory network (tests/support/network_run.h) ---------

using test::ExpectSameRecord;
using test::RunOverNetwork;

Scenario Example1(int repetitions) {
  return test::Example1Study(repetitions);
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
  const int kills = test::ExpectSameRecordUnderKills(Example1(8), {11u, 12u, 13u, 14u}, 0.01,
                                                     test::Victim::kLastAgent);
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

namespace dlc {
namespace {

// The plant keeps nothing: a new plant_server starts from IDLE, hears the coordinator's
// repeated START and runs the repetition again from step 0; deterministic, with the agents'
// inputs unchanged, it gives the same samples (an agent answers a repeated output again).
TEST(LockStepProtocolTest, ThePlantKilledAndRestartedAnywhereGivesTheSameResult) {
  const int kills =
      test::ExpectSameRecordUnderKills(Example1(8), {21u, 22u, 23u}, 0.003, test::Victim::kPlant);
  EXPECT_GT(kills, 20) << "too few restarts to mean anything";
  std::cout << "plant restarts: " << kills << std::endl;
}

// The coordinator resumes from its journal (and the agents answer a repeated END with the
// report they saved), at every point of a repetition, STOPPING included.
TEST(LockStepProtocolTest, TheCoordinatorKilledAndRestartedAnywhereGivesTheSameResult) {
  const int kills = test::ExpectSameRecordUnderKills(Example1(8), {31u, 32u, 33u}, 0.003,
                                                     test::Victim::kCoordinator);
  EXPECT_GT(kills, 20) << "too few restarts to mean anything";
  std::cout << "coordinator restarts: " << kills << std::endl;
}

}  // namespace
}  // namespace dlc
