// cli/launched_processes.h: the programs of a launch plan started and watched, with real
// processes (sh): the coordinator's end ends the run with its exit code and its stdout echoed
// and logged; another program's failure stops the rest at once, naming it; a signal stops all.
#include "cli/launched_processes.h"

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace dlc {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A plan of a plant, one agent and a coordinator, each a shell line, logging into `out`/logs.
LaunchPlan ShellPlan(const fs::path& out, const std::string& plant, const std::string& agent,
                     const std::string& coordinator) {
  LaunchPlan plan;
  plan.out = out;
  plan.memory = out / "memory";
  plan.logs = out / "logs";
  fs::create_directories(plan.logs);
  for (const auto& [name, line] : {std::pair<std::string, std::string>{"plant_server", plant},
                                   {"axis_agent0", agent},
                                   {"coordinator", coordinator}}) {
    plan.programs.push_back(
        {name, {"/bin/sh", "-c", line}, (plan.logs / (name + ".log")).string()});
  }
  return plan;
}

std::string Contents(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

TEST(LaunchedProcessesTest, TheCoordinatorsEndEndsTheRun) {
  test::FreshDir out("launched_ok");
  FolderLock lock(out.string(), "--out");
  LaunchedProcesses run(ShellPlan(out, "sleep 1", "echo agent says >&2; sleep 1",
                                  "echo rep 1/2; echo rep 2/2; exit 0"));
  run.Start(lock);
  volatile std::sig_atomic_t no_signal = 0;
  std::ostringstream echo, said;
  const Clock::time_point start = Clock::now();
  const LaunchOutcome outcome = run.Watch(no_signal, echo, said);
  EXPECT_LT(SecondsSince(start), 10.0) << "the others stopped after the coordinator's end";
  EXPECT_EQ(outcome.how, LaunchOutcome::How::kCoordinatorEnded);
  EXPECT_EQ(outcome.exit_code, 0);
  EXPECT_EQ(echo.str(), "rep 1/2\nrep 2/2\n");
  EXPECT_EQ(Contents(out / "logs" / "coordinator.log"), "rep 1/2\nrep 2/2\n");
  EXPECT_EQ(Contents(out / "logs" / "axis_agent0.log"), "agent says\n");
  EXPECT_EQ(said.str(), "");
  EXPECT_TRUE(run.StopRecorder()) << "no recorder: nothing to stop";
}

TEST(LaunchedProcessesTest, TheCoordinatorsFailureIsItsExitCode) {
  test::FreshDir out("launched_coordinator_fails");
  FolderLock lock(out.string(), "--out");
  LaunchedProcesses run(ShellPlan(out, "sleep 1", "sleep 1", "echo bad peer >&2; exit 4"));
  run.Start(lock);
  volatile std::sig_atomic_t no_signal = 0;
  std::ostringstream echo, said;
  const LaunchOutcome outcome = run.Watch(no_signal, echo, said);
  EXPECT_EQ(outcome.how, LaunchOutcome::How::kCoordinatorEnded);
  EXPECT_EQ(outcome.exit_code, 4);
  EXPECT_NE(said.str().find("dlc launch: coordinator exited with status 4; see " +
                            (out / "logs" / "coordinator.log").string()),
            std::string::npos)
      << said.str();
  EXPECT_NE(said.str().find("bad peer"), std::string::npos) << "the log's tail";
}

TEST(LaunchedProcessesTest, AnotherProgramsFailureStopsTheRest) {
  test::FreshDir out("launched_agent_fails");
  FolderLock lock(out.string(), "--out");
  LaunchedProcesses run(
      ShellPlan(out, "sleep 30", "echo no memory >&2; exit 3", "echo rep 1/9; sleep 30"));
  run.Start(lock);
  volatile std::sig_atomic_t no_signal = 0;
  std::ostringstream echo, said;
  const Clock::time_point start = Clock::now();
  const LaunchOutcome outcome = run.Watch(no_signal, echo, said);
  EXPECT_LT(SecondsSince(start), 10.0) << "the coordinator was not left to run";
  EXPECT_EQ(outcome.how, LaunchOutcome::How::kProgramFailed);
  EXPECT_EQ(outcome.exit_code, 3);
  EXPECT_NE(said.str().find("dlc launch: axis_agent0 exited with status 3; stopping the others"),
            std::string::npos)
      << said.str();
  EXPECT_NE(said.str().find("no memory"), std::string::npos) << said.str();
}

// LCM's tcpq client writes retry lines after the program's own error, while it exits: the
// excerpt of the log still shows the error, then the last lines.
TEST(LaunchedProcessesTest, TheErrorLineLeadsTheExcerptWhenLinesFollowIt) {
  test::FreshDir out("launched_error_then_noise");
  FolderLock lock(out.string(), "--out");
  LaunchedProcesses run(ShellPlan(
      out, "sleep 30", "sleep 30",
      "echo 'coordinator: error: LCM lost its connection' >&2; "
      "for i in 1 2 3 4 5 6 7; do echo \"LCM tcpq: connecting... $i\" >&2; done; exit 1"));
  run.Start(lock);
  volatile std::sig_atomic_t no_signal = 0;
  std::ostringstream echo, said;
  const LaunchOutcome outcome = run.Watch(no_signal, echo, said);
  EXPECT_EQ(outcome.exit_code, 1);
  const std::string text = said.str();
  const size_t error = text.find("  | coordinator: error: LCM lost its connection\n  | ...\n");
  EXPECT_NE(error, std::string::npos) << text;
  EXPECT_NE(text.find("  | LCM tcpq: connecting... 7\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("connecting... 2"), std::string::npos) << "only the tail: " << text;
}

TEST(LaunchedProcessesTest, ASignalStopsEveryProgram) {
  test::FreshDir out("launched_signal");
  FolderLock lock(out.string(), "--out");
  LaunchedProcesses run(ShellPlan(out, "sleep 30", "sleep 30", "sleep 30"));
  run.Start(lock);
  volatile std::sig_atomic_t signal = SIGINT;
  std::ostringstream echo, said;
  const Clock::time_point start = Clock::now();
  const LaunchOutcome outcome = run.Watch(signal, echo, said);
  EXPECT_LT(SecondsSince(start), 10.0);
  EXPECT_EQ(outcome.how, LaunchOutcome::How::kInterrupted);
  EXPECT_EQ(outcome.exit_code, 130);
  EXPECT_EQ(said.str(), "dlc launch: interrupted; stopping every process\n");
}

TEST(LaunchedProcessesTest, TheOutFolderIsHandedDownToTheCoordinatorOnly) {
  test::FreshDir out("launched_hand_down");
  FolderLock lock(out.string(), "--out");
  // A descriptor of the folder, open in the program: the lock it shares (FolderLock takes it).
  const std::string try_lock = "for f in /proc/$$/fd/*; do [ \"$(readlink $f)\" = " +
                               out.string() + " ] && echo shared; done; echo checked";
  LaunchedProcesses run(ShellPlan(out, try_lock + " >&2; sleep 1", "sleep 1",
                                  "sleep 0.5; " + try_lock));
  run.Start(lock);
  volatile std::sig_atomic_t no_signal = 0;
  std::ostringstream echo, said;
  const LaunchOutcome outcome = run.Watch(no_signal, echo, said);
  EXPECT_EQ(outcome.exit_code, 0);
  EXPECT_EQ(echo.str(), "shared\nchecked\n");
  EXPECT_EQ(Contents(out / "logs" / "plant_server.log"), "checked\n");
}

}  // namespace
}  // namespace dlc
