// SessionView: follows the session of the latest START, completes a repetition once every
// axis's first report of it is in (repeats and other sessions ignored), tells the pace and the
// time left, marks unverified channels; Sparkline draws a log scale.
#include "cli/session_view.h"

#include <string>

#include <gtest/gtest.h>

namespace dlc {
namespace {

repetition_t Repetition(std::int64_t session, int rep, int8_t phase) {
  repetition_t m{};
  m.session = session;
  m.rep = rep;
  m.steps = 10;
  m.sample_time = 0.01;
  m.mode = repetition_t::LOCKSTEP;
  m.phase = phase;
  return m;
}

plant_status_t Status(std::int64_t session, int axes) {
  plant_status_t m{};
  m.session = session;
  m.num_axes = axes;
  m.misses.assign(axes, 0);
  m.applied_digest.assign(axes, 0);
  m.retransmissions = 7;
  return m;
}

axis_report_t Report(std::int64_t session, int rep, int axis, double max_abs) {
  axis_report_t m{};
  m.session = session;
  m.rep = rep;
  m.axis = axis;
  m.max_abs_error = max_abs;
  m.rms_error = max_abs / 2;
  m.num_samples = 11;
  return m;
}

bool Contains(const std::vector<std::string>& lines, const std::string& text) {
  for (const std::string& line : lines) {
    if (line.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(SessionViewTest, CompletesARepetitionWhenEveryAxisReported) {
  SessionView view(4);
  view.OnRepetition(Repetition(5, 1, repetition_t::START), 0.0);
  view.OnPlantStatus(Status(5, 2), 0.1);
  EXPECT_EQ(view.axes_seen(), 2);
  EXPECT_FALSE(view.OnReport(0, Report(5, 1, 0, 2.0), 0.2));
  EXPECT_FALSE(view.OnReport(0, Report(5, 1, 0, 9.0), 0.2));  // a repeat: ignored
  EXPECT_FALSE(view.OnReport(1, Report(6, 1, 1, 1.0), 0.2));  // another session's
  EXPECT_EQ(view.OnReport(1, Report(5, 1, 1, 0.5), 1.0), 1);
  EXPECT_NE(view.RepetitionLine(1).find("axis0 max|e| 2.000e+00 rms 1.000e+00"), std::string::npos)
      << view.RepetitionLine(1);
  view.OnRepetition(Repetition(5, 2, repetition_t::START), 1.0);
  view.OnReport(0, Report(5, 2, 0, 1.0), 2.0);
  EXPECT_EQ(view.OnReport(1, Report(5, 2, 1, 0.25), 3.0), 2);
  const std::vector<std::string> screen = view.Screen();
  EXPECT_TRUE(Contains(screen, "rep 2/4 running")) << screen.front();
  EXPECT_TRUE(Contains(screen, "axis1  rep 2  max|e| 2.500e-01"));
  EXPECT_TRUE(Contains(screen, "retransmissions 7"));
  // Two repetitions 2 s apart: 2 s each, 2 left.
  EXPECT_TRUE(Contains(screen, "pace 2.000 s/repetition, time left 4.0 s (2 repetitions)"));
  EXPECT_FALSE(Contains(screen, "unverified"));
}

TEST(SessionViewTest, ANewSessionReplacesTheOldAndUnverifiedChannelsAreMarked) {
  SessionView view;
  view.OnRepetition(Repetition(5, 3, repetition_t::START), 0.0);
  view.OnPlantStatus(Status(5, 1), 0.0);
  view.OnReport(0, Report(5, 3, 0, 2.0), 0.0);
  view.OnRepetition(Repetition(9, 4, repetition_t::END), 0.0);  // not a START: not followed
  EXPECT_EQ(view.session(), 5);
  view.OnRepetition(Repetition(9, 1, repetition_t::START), 0.0);
  EXPECT_EQ(view.session(), 9);
  EXPECT_EQ(view.rep(), 1);
  EXPECT_EQ(view.num_axes(), 0);  // the old run's figures are gone
  view.SetUnverified({"AXIS0_REPORT"});
  view.SetRejected("2 unsigned", 1);
  view.OnPlantStatus(Status(9, 1), 0.0);
  view.OnReport(0, Report(9, 1, 0, 1.0), 0.0);
  const std::vector<std::string> screen = view.Screen();
  EXPECT_TRUE(Contains(screen, "max|e| 1.000e+00  rms 5.000e-01  ▄ (unverified)"));
  EXPECT_TRUE(Contains(screen, "rejected  2 unsigned, undecodable 1"));
  EXPECT_TRUE(Contains(screen, "pace: -"));  // one repetition: no pace yet
  view.OnRepetition(Repetition(9, 2, repetition_t::START), 1.0);
  view.OnReport(0, Report(9, 2, 0, 1.0), 1.5);
  EXPECT_TRUE(Contains(view.Screen(), "pace 1.500 s/repetition, time left unknown"));
}

TEST(SessionViewTest, SparklineIsALogScale) {
  EXPECT_EQ(Sparkline({1.0, 10.0, 100.0}), "▁▅█");  // 10 is half way on a log scale
  EXPECT_EQ(Sparkline({}), "");
  EXPECT_EQ(Sparkline({3.0, 0.0}), "▄?");
}

}  // namespace
}  // namespace dlc
