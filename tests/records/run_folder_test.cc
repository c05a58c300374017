// dlc/records/run_folder.h: --force deletes exactly a run's files in its --out (stale plots of
// more axes included), nothing of anyone else's.
#include "dlc/records/run_folder.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace dlc {
namespace {

namespace fs = std::filesystem;

TEST(RunFolderTest, DeletesARunsFilesAndNothingElse) {
  test::FreshDir dir("run_folder");
  EXPECT_FALSE(HoldsRunResults(dir.string()));
  for (const char* name :
       {"errors.csv", "history.csv", "plant_stats.csv", "coordinator.completed",
        "error_history_axis2.svg", "error_per_repetition.png", ".dlc-write-probe.123",
        "notes.txt", "errors.csv.bak"}) {
    std::ofstream(dir / name) << "x";
  }
  fs::create_directories(dir / "memory");
  std::ofstream(dir / "memory" / "axis0.svg") << "x";  // inside a folder: not a result here
  EXPECT_TRUE(HoldsRunResults(dir.string()));
  EXPECT_EQ(DeleteRunResults(dir.string()),
            (std::vector<std::string>{".dlc-write-probe.123", "coordinator.completed",
                                      "error_history_axis2.svg", "error_per_repetition.png",
                                      "errors.csv", "history.csv", "plant_stats.csv"}));
  EXPECT_FALSE(HoldsRunResults(dir.string()));
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  EXPECT_TRUE(fs::exists(dir / "errors.csv.bak"));
  EXPECT_TRUE(fs::exists(dir / "memory" / "axis0.svg"));
  EXPECT_TRUE(DeleteRunResults(dir.string()).empty());
}

TEST(RunFolderTest, AJournalAloneIsAnEarlierRun) {
  test::FreshDir dir("run_folder_journal");
  std::ofstream(dir / "coordinator.journal") << "x";
  EXPECT_TRUE(HoldsRunResults(dir.string()));
  EXPECT_TRUE(IsRunResultName("coordinator.journal"));
  EXPECT_TRUE(IsRunResultName("axes.csv")) << "the axes' labels go with the run";
  EXPECT_FALSE(IsRunResultName("scenario.yaml"));
}

}  // namespace
}  // namespace dlc
