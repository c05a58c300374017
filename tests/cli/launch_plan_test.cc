// cli/launch_plan.h: what `dlc launch` starts, decided before anything starts (each program's
// command line from the options), and what it does with its --out (cleared only of a dlc
// run's files and only when asked, resumed with the journal's session, the partial results
// named).
#include "cli/launch_plan.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/records/run_journal.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

namespace fs = std::filesystem;
using Args = std::vector<std::string>;

SplitFiles TwoAxes() {
  return {"/c/plant.yaml", {"/c/axis0.yaml", "/c/axis1.yaml"}, "/c/coordinator.yaml"};
}

TEST(LaunchPlanTest, EachProgramGetsItsOwnFileAndTheSession) {
  LaunchOptions options;
  options.out_dir = "/runs/a";
  const LaunchPlan plan = PlanLaunch(options, "/bin/dlc", TwoAxes(), "1234");
  EXPECT_EQ(plan.out, fs::path("/runs/a"));
  EXPECT_EQ(plan.memory, fs::path("/runs/a/memory"));
  EXPECT_EQ(plan.logs, fs::path("/runs/a/logs"));
  EXPECT_TRUE(plan.lcm_log.empty());
  ASSERT_EQ(plan.programs.size(), 4u);
  EXPECT_EQ(plan.programs[0].name, "plant_server");
  EXPECT_EQ(plan.programs[0].argv,
            (Args{"/bin/dlc/plant_server", "--config", "/c/plant.yaml", "--session", "1234"}));
  EXPECT_EQ(plan.programs[0].log, "/runs/a/logs/plant_server.log");
  EXPECT_EQ(plan.programs[2].name, "axis_agent1");
  EXPECT_EQ(plan.programs[2].argv,
            (Args{"/bin/dlc/axis_agent", "--config", "/c/axis1.yaml", "--session", "1234",
                  "--memory", "/runs/a/memory"}));
  EXPECT_EQ(plan.programs[2].log, "/runs/a/logs/axis_agent1.log");
  EXPECT_EQ(plan.coordinator().name, "coordinator");
  EXPECT_EQ(plan.coordinator().argv,
            (Args{"/bin/dlc/coordinator", "--config", "/c/coordinator.yaml", "--session", "1234",
                  "--out", "/runs/a"}));
}

TEST(LaunchPlanTest, OptionsGoToTheProgramsTheyAreFor) {
  LaunchOptions options;
  options.out_dir = "relative";
  options.lcm_url = "udpm://239.255.76.70:7700?ttl=0";
  options.lcm_log = "logs/../run.lcmlog";
  options.keys_dir = "/keys";
  options.realtime_priority = 40;
  options.plots = false;
  const LaunchPlan plan = PlanLaunch(options, "/b", TwoAxes(), "9");
  EXPECT_EQ(plan.out, fs::absolute("relative"));
  EXPECT_EQ(plan.lcm_log, fs::absolute("run.lcmlog"));
  EXPECT_EQ(plan.lcm_url, options.lcm_url);
  EXPECT_EQ(plan.programs[0].argv,
            (Args{"/b/plant_server", "--config", "/c/plant.yaml", "--session", "9", "--lcm-url",
                  options.lcm_url, "--keys", "/keys/plant.key", "--realtime-priority", "40"}));
  EXPECT_EQ(plan.programs[1].argv,
            (Args{"/b/axis_agent", "--config", "/c/axis0.yaml", "--session", "9", "--lcm-url",
                  options.lcm_url, "--keys", "/keys/axis0.key", "--memory",
                  (fs::absolute("relative") / "memory").string()}));
  EXPECT_EQ(plan.coordinator().argv,
            (Args{"/b/coordinator", "--config", "/c/coordinator.yaml", "--session", "9",
                  "--lcm-url", options.lcm_url, "--keys", "/keys/coordinator.key", "--out",
                  fs::absolute("relative").string(), "--no-plots"}));
}

TEST(LaunchPlanTest, MissingProgramsAreNamed) {
  test::FreshDir bin("launch_plan_bin");
  std::ofstream(bin / "plant_server") << "";
  std::ofstream(bin / "axis_agent") << "";
  try {
    RequirePrograms(bin);
    FAIL() << "a missing coordinator was not found";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), (bin / "coordinator").string() +
                                         " not found; build it: cmake --build <build dir> "
                                         "--target coordinator");
  }
  std::ofstream(bin / "coordinator") << "";
  EXPECT_NO_THROW(RequirePrograms(bin));
}

TEST(LaunchPlanTest, AFolderOfAnotherKindIsRefusedAndKept) {
  test::FreshDir out("launch_plan_foreign");
  std::ofstream(out / "thesis.tex") << "x";
  std::ofstream(out / "errors.csv") << "x";
  std::ostringstream said;
  try {
    ClearForFreshRun(out, /*force=*/true, said);
    FAIL() << "a folder with a foreign file was cleared";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("holds thesis.tex, not of a dlc run"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(fs::exists(out / "thesis.tex"));
  EXPECT_TRUE(fs::exists(out / "errors.csv"));
  EXPECT_EQ(said.str(), "");
}

TEST(LaunchPlanTest, AnEarlierRunIsClearedOnlyWithForce) {
  test::FreshDir out("launch_plan_earlier");
  std::ostringstream said;
  ClearForFreshRun(out, false, said);  // empty: ready
  EXPECT_EQ(said.str(), "");
  fs::create_directories(out / "memory");
  fs::create_directories(out / "logs");
  std::ofstream(out / "memory" / "axis0.memory") << "x";
  std::ofstream(out / "errors.csv") << "x";
  std::ofstream(out / "error_history_axis0.svg") << "x";
  EXPECT_THROW(ClearForFreshRun(out, false, said), std::runtime_error);
  EXPECT_TRUE(fs::exists(out / "errors.csv"));
  std::ofstream(out / kRunJournalFileName) << "x";
  try {
    ClearForFreshRun(out, false, said);
    FAIL() << "an interrupted run was cleared without --force";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("holds an interrupted run"), std::string::npos);
  }
  ClearForFreshRun(out, true, said);
  EXPECT_EQ(said.str(), "dlc launch: --force: cleared " + out.string() +
                            " of an earlier run (deleted coordinator.journal, "
                            "error_history_axis0.svg, errors.csv, logs, memory)\n");
  EXPECT_TRUE(fs::is_empty(out.path()));
}

TEST(LaunchPlanTest, LogsAndMemoryAloneAreClearedUnasked) {
  test::FreshDir out("launch_plan_logs");
  fs::create_directories(out / "logs");
  std::ostringstream said;
  ClearForFreshRun(out, false, said);
  EXPECT_EQ(said.str(), "dlc launch: cleared " + out.string() +
                            " of an earlier run (deleted logs)\n");
  EXPECT_FALSE(fs::exists(out / "logs"));
}

TEST(LaunchPlanTest, ResumeNeedsAnInterruptedRun) {
  test::FreshDir out("launch_plan_resume");
  std::ostringstream said;
  EXPECT_THROW(ResumedSession(out, said), std::runtime_error);
  std::ofstream(out / kRunCompletedFileName) << "x";
  EXPECT_FALSE(ResumedSession(out, said).has_value());
  EXPECT_NE(said.str().find("holds a completed run"), std::string::npos) << said.str();
  EXPECT_TRUE(fs::exists(out / kRunCompletedFileName));

  RunSpec run;
  run.session = 4242;
  run.num_axes = 1;
  run.steps = 2;
  run.repetitions = 3;
  run.sample_time = 0.5;
  { RunJournal journal((out / kRunJournalFileName).string(), run); }
  said.str("");
  EXPECT_EQ(ResumedSession(out, said), std::optional<std::string>("4242"));
  EXPECT_EQ(said.str(), "dlc launch: resuming the run in " + out.string() + " (session 4242)\n");
}

TEST(LaunchPlanTest, PartialResultsAreNamed) {
  test::FreshDir out("launch_plan_partial");
  EXPECT_EQ(PartialResultsNote(out, "/l/coordinator.log"),
            "dlc launch: no repetition completed, no results\n");
  std::ofstream(out / "errors.csv") << "x";
  std::ofstream(out / kRunJournalFileName) << "x";
  EXPECT_EQ(PartialResultsNote(out, "/l/coordinator.log"),
            "dlc launch: partial results (the repetitions done) in " +
                (out / "errors.csv").string() + " and " + (out / "history.csv").string() +
                "; see /l/coordinator.log\ndlc launch: to continue the run where it stopped: "
                "dlc launch --resume with the same arguments (--out " + out.string() + ")\n");
}

}  // namespace
}  // namespace dlc
