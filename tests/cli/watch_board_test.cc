// cli/watch_board.h: the view of `dlc watch`, fed messages as LCM would deliver them.
#include "cli/watch_board.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/protocol/refusal.h"

namespace dlc {
namespace {

using Clock = WatchBoard::Clock;

repetition_t Repetition(std::int64_t session, int rep, std::int8_t phase) {
  repetition_t m{};
  m.session = session;
  m.rep = rep;
  m.steps = 50;
  m.sample_time = 0.02;
  m.mode = repetition_t::LOCKSTEP;
  m.phase = phase;
  return m;
}

axis_report_t Report(std::int64_t session, int rep, int axis, double max_abs_error,
                     int held = 0) {
  axis_report_t m{};
  m.session = session;
  m.rep = rep;
  m.axis = axis;
  m.max_abs_error = max_abs_error;
  m.rms_error = max_abs_error / 2;
  m.num_inputs = 4;
  m.input.assign(4, 0.0);
  m.held.assign(4, 0);
  for (int k = 0; k < held; ++k) m.held[k] = 1;
  return m;
}

plant_status_t Status(std::int64_t session, int num_axes) {
  plant_status_t m{};
  m.session = session;
  m.num_axes = num_axes;
  m.misses.assign(num_axes, 0);
  m.applied_digest.assign(num_axes, 0);
  m.retransmissions = 3;
  m.restarts = 1;
  m.ignored_messages = 5;
  return m;
}

constexpr std::int64_t kSession = 42;
const Clock::time_point kT0{};

TEST(WatchBoardTest, OneLinePerRepetitionOnceEveryAxisReportedIt) {
  WatchBoard board({0, 3, 12});
  board.OnRepetition(Repetition(kSession, 1, repetition_t::START), true, kT0);
  board.OnPlantStatus(Status(kSession, 2), true);
  board.OnReport(Report(kSession, 1, 0, 0.5), true);
  EXPECT_TRUE(board.TakeLines().empty()) << "axis 1 has not reported yet";
  board.OnReport(Report(kSession, 1, 1, 0.25, 2), true);
  const std::vector<std::string> lines = board.TakeLines();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0],
            "rep 1/3  axis0 max|e| 5.000e-01 rms 2.500e-01  axis1 max|e| 2.500e-01 rms "
            "1.250e-01, 2 missed  plant: 0 missed, 3 retransmitted, 1 restarts, 5 ignored");
  board.OnReport(Report(kSession, 1, 1, 0.25), true);  // repeated: nothing new
  EXPECT_TRUE(board.TakeLines().empty());
}

// An agent's refusal (no samples, no inputs; its error fields carry the session of the memory
// it refused) is no report: nothing of it is shown as an axis's errors.
TEST(WatchBoardTest, AnAgentsRefusalIsNotShownAsAReport) {
  WatchBoard board({0, 3, 12});
  board.OnRepetition(Repetition(kSession, 1, repetition_t::START), true, kT0);
  board.OnPlantStatus(Status(kSession, 2), true);
  const std::string before = board.Screen(kT0, "none");
  board.OnReport(RefusalReport(kSession, 0, 2, 0x7000000012345678), true);
  EXPECT_EQ(board.Screen(kT0, "none"), before) << "nothing of it shown";
  board.OnReport(Report(kSession, 1, 1, 0.25), true);
  board.OnReport(Report(kSession, 1, 0, 0.5), true);
  const std::vector<std::string> lines = board.TakeLines();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("rep 1/3  axis0 max|e| 5.000e-01 rms 2.500e-01  axis1", 0), 0u)
      << lines[0];
}

TEST(WatchBoardTest, AReportNotHeardIsSaidOnceTheRepetitionAfterTheNextStarted) {
  WatchBoard board({0, 0, 12});
  board.OnRepetition(Repetition(kSession, 1, repetition_t::START), true, kT0);
  board.OnPlantStatus(Status(kSession, 2), true);
  board.OnReport(Report(kSession, 1, 0, 0.5), true);  // axis 1's report of rep 1 is lost
  board.OnRepetition(Repetition(kSession, 2, repetition_t::START), true, kT0);
  EXPECT_TRUE(board.TakeLines().empty()) << "it may still be on its way";
  board.OnReport(Report(kSession, 2, 0, 0.4), true);
  board.OnReport(Report(kSession, 2, 1, 0.2), true);
  EXPECT_TRUE(board.TakeLines().empty()) << "lines stay in order";
  board.OnRepetition(Repetition(kSession, 3, repetition_t::START), true, kT0);
  const std::vector<std::string> lines = board.TakeLines();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NE(lines[0].find("rep 1  axis0 max|e| 5.000e-01"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("axis1 no report heard"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("rep 2  axis0 max|e| 4.000e-01"), std::string::npos) << lines[1];
  board.OnRepetition(Repetition(kSession, 3, repetition_t::STOP), true, kT0);
  EXPECT_TRUE(board.ended());
  const std::vector<std::string> last = board.TakeLines();
  ASSERT_EQ(last.size(), 2u);
  EXPECT_NE(last[0].find("rep 3  axis0 no report heard  axis1 no report heard"),
            std::string::npos)
      << last[0];
  EXPECT_EQ(last[1], "session 42 stopped after repetition 3");
}

TEST(WatchBoardTest, TheEndNamesTheRunsLastRepetitionEvenWhenItsStartWasMissed) {
  WatchBoard board({0, 0, 12});
  board.OnRepetition(Repetition(kSession, 1, repetition_t::START), true, kT0);
  board.OnRepetition(Repetition(kSession, 2, repetition_t::STOP), true, kT0);  // START 2 lost
  const std::vector<std::string> lines = board.TakeLines();
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back(), "session 42 stopped after repetition 2");
}

TEST(WatchBoardTest, OtherSessionsAreCountedNeverShownAndANewRunIsFollowed) {
  WatchBoard board({0, 0, 12});
  board.OnRepetition(Repetition(kSession, 1, repetition_t::START), true, kT0);
  board.OnReport(Report(7, 1, 0, 9.0), true);
  board.OnPlantStatus(Status(7, 2), true);
  EXPECT_EQ(board.other_session_messages(), 2);
  EXPECT_EQ(board.Screen(kT0, "none").find("9.000e+00"), std::string::npos);
  EXPECT_NE(board.Screen(kT0, "none").find("plant: no status yet"), std::string::npos);
  board.OnRepetition(Repetition(8, 1, repetition_t::START), true, kT0);
  EXPECT_EQ(board.session(), 8) << "a START of another session: a new run, watched";

  WatchBoard pinned({kSession, 0, 12});
  pinned.OnRepetition(Repetition(8, 1, repetition_t::START), true, kT0);
  EXPECT_EQ(pinned.session(), kSession) << "--session: no other is followed";
  EXPECT_EQ(pinned.other_session_messages(), 1);
}

TEST(WatchBoardTest, TheScreenShowsEachAxisTheTimeLeftAndWhatWasNotChecked) {
  WatchBoard board({0, 10, 12});
  for (int rep = 1; rep <= 3; ++rep) {
    board.OnRepetition(Repetition(kSession, rep, repetition_t::START), true,
                       kT0 + std::chrono::seconds(rep - 1));
    board.OnReport(Report(kSession, rep, 0, 1.0 / rep), true);
    board.OnReport(Report(kSession, rep, 1, 0.1 / rep), false);
  }
  board.OnPlantStatus(Status(kSession, 2), false);
  const std::string screen = board.Screen(kT0 + std::chrono::seconds(2), "1 bad tag");
  EXPECT_NE(screen.find("session 42  lockstep  p = 50  T = 0.02 s  repetition 3/10 (running)"),
            std::string::npos)
      << screen;
  // One repetition a second, rep 3 just started: 8 repetitions (3 .. 10) left.
  EXPECT_NE(screen.find("time left: about 8 s at 1.000e+00 s per repetition"), std::string::npos)
      << screen;
  EXPECT_NE(screen.find("0      3     3.333e-01  1.667e-01  0       █▄▁\n"), std::string::npos)
      << screen;
  EXPECT_NE(screen.find("1      3     3.333e-02  1.667e-02  0       █▄▁  [unverified]\n"),
            std::string::npos)
      << screen;
  EXPECT_NE(screen.find("3 retransmissions, 1 restarts, 5 ignored messages  [unverified]"),
            std::string::npos)
      << screen;
  EXPECT_NE(screen.find("rejected here: 1 bad tag; 0 messages of other sessions"),
            std::string::npos)
      << screen;
}

TEST(WatchBoardTest, JoinedMidRunItSaysNothingOfTheRepetitionsBefore) {
  WatchBoard board({0, 0, 12});
  board.OnRepetition(Repetition(kSession, 57, repetition_t::START), true, kT0);
  board.OnPlantStatus(Status(kSession, 1), true);
  board.OnReport(Report(kSession, 57, 0, 0.5), true);
  const std::vector<std::string> lines = board.TakeLines();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("rep 57  axis0 max|e| 5.000e-01", 0), 0u) << lines[0];
}

}  // namespace
}  // namespace dlc
