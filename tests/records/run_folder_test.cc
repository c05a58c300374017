// dlc/records/run_folder.h: --force deletes exactly a run's files in its --out (stale plots of
// more axes included), nothing of anyone else's; and the coordinator's folder through a run:
// a resumed journal's CSVs rewritten to hold exactly its repetitions (whether they were ahead
// of it or behind), a completed run left alone, --force, results without a journal refused.
// The truth each resumed folder is held to: the files of the same repetitions recorded in one
// go, in a folder of its own.
#include "dlc/records/history_rows.h"
#include "dlc/records/run_folder.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/common/tracking_error.h"
#include "dlc/storage/folder_lock.h"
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

constexpr int kSteps = 3;
constexpr int kRepetitions = 4;

RunSpec TheRun(int64_t session = 41) {
  RunSpec run;
  run.session = session;
  run.num_axes = 2;
  run.steps = kSteps;
  run.repetitions = kRepetitions;
  run.tolerance = 0.0;
  run.sample_time = 0.25;
  return run;
}

const std::vector<AxisLabel> kLabels = {{"r", "m"}, {"theta", "rad"}};

// Repetition `rep`'s reports, axis by axis: numbers unlike every other repetition's, so that a
// row of the wrong repetition shows.
std::vector<AxisRepetitionReport> Repetition(int rep) {
  std::vector<AxisRepetitionReport> reports;
  for (int axis = 0; axis < 2; ++axis) {
    AxisRepetitionReport r;
    r.rep = rep;
    r.axis = axis;
    r.desired = Eigen::VectorXd::LinSpaced(kSteps + 1, 0.0, 1.0 / 3.0);
    r.output = r.desired * (1.0 - 1.0 / (5.0 * rep + axis + 1));
    r.input = Eigen::VectorXd::Constant(kSteps, 1.0 / (rep + axis + 3));
    const ErrorNorms norms = ErrorNormsOf(TrackingError(r.desired, r.output));
    r.max_abs_error = norms.max_abs;
    r.rms_error = norms.rms;
    reports.push_back(r);
  }
  return reports;
}

std::string Contents(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Every file of `dir` (by name) with its contents.
std::map<std::string, std::string> Files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    files[entry.path().filename().string()] = Contents(entry.path());
  }
  return files;
}

// A coordinator's folder that recorded repetitions 1..n and was then killed (the folder
// dropped without End()): its journal holds them.
void RecordAndDie(const fs::path& dir, int n) {
  RunFolder folder(dir.string());
  ASSERT_FALSE(folder.Begin(TheRun(), kLabels).completed);
  for (int rep = 1; rep <= n; ++rep) folder.Record(Repetition(rep));
}

// The CSVs of repetitions 1..n recorded in one go, in a folder of their own.
struct Straight {
  std::string errors, history;
};
Straight RecordedStraight(int n) {
  test::FreshDir dir("run_folder_straight_" + std::to_string(n));
  RunFolder folder(dir.string());
  folder.Begin(TheRun(), kLabels);
  for (int rep = 1; rep <= n; ++rep) folder.Record(Repetition(rep));
  return {Contents(dir / "errors.csv"), Contents(dir / "history.csv")};
}

int Rows(const std::string& csv) {
  std::istringstream lines(csv);
  int rows = -1;  // the header
  for (std::string line; std::getline(lines, line);) ++rows;
  return rows;
}

TEST(RunFolderTest, ANewRunBeginsWithAJournalAndNoResults) {
  test::FreshDir dir("run_folder_new");
  RunFolder folder(dir.string());
  RunSpec asked = TheRun();
  asked.session = 0;  // no --session: a new one
  const RunFolder::Beginning beginning = folder.Begin(asked, kLabels);
  EXPECT_FALSE(beginning.completed);
  EXPECT_TRUE(beginning.record.repetitions.empty());
  EXPECT_NE(folder.run().session, 0);
  EXPECT_EQ(folder.recorded(), 0);
  EXPECT_TRUE(fs::exists(dir / "coordinator.journal"));
  EXPECT_EQ(Contents(dir / "axes.csv"), "axis,name,unit\n0,r,m\n1,theta,rad\n");
  EXPECT_FALSE(fs::exists(dir / "errors.csv"));
  EXPECT_FALSE(fs::exists(dir / "history.csv"));

  folder.Record(Repetition(1));
  EXPECT_EQ(folder.recorded(), 1);
  EXPECT_EQ(Rows(Contents(dir / "errors.csv")), 2);  // one per axis
  EXPECT_EQ(Rows(Contents(dir / "history.csv")), 2 * (kSteps + 1));
  EXPECT_THROW(folder.Begin(asked, kLabels), std::logic_error) << "begun once";
}

// The journal and the rows apart (the coordinator's two recording threads): the rows may lag
// the journal, come in order or not at all, and end as the rows recorded in one go.
TEST(RunFolderTest, RowsAppendedBehindTheJournalAreTheRowsRecordedInOneGo) {
  test::FreshDir dir("run_folder_rows_behind");
  RunFolder folder(dir.string());
  folder.Begin(TheRun(), kLabels);
  folder.RecordInJournal(Repetition(1));
  folder.RecordInJournal(Repetition(2));
  EXPECT_EQ(folder.recorded(), 2);
  EXPECT_FALSE(fs::exists(dir / "errors.csv")) << "no rows yet";
  EXPECT_THROW(folder.AppendRows(Repetition(2)), std::logic_error) << "repetition 1's first";
  EXPECT_FALSE(fs::exists(dir / "errors.csv")) << "nothing appended by the refused call";
  folder.AppendRows(Repetition(1));
  folder.RecordInJournal(Repetition(3));
  folder.AppendRows(Repetition(2));
  folder.AppendRows(Repetition(3));
  EXPECT_THROW(folder.AppendRows(Repetition(3)), std::logic_error) << "once";
  const Straight straight = RecordedStraight(3);
  EXPECT_EQ(Contents(dir / "errors.csv"), straight.errors);
  EXPECT_EQ(Contents(dir / "history.csv"), straight.history);
}

TEST(RunFolderTest, TheFolderIsClaimed) {
  test::FreshDir dir("run_folder_claimed");
  const RunFolder first(dir.string());
  try {
    RunFolder second(dir.string());
    FAIL() << "a second claim of one folder was allowed";
  } catch (const FolderLockError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos) << e.what();
  }
}

TEST(RunFolderTest, AResumedJournalsCsvsLoseRowsItNeverRecorded) {
  test::FreshDir dir("run_folder_ahead");
  RecordAndDie(dir, 2);
  // Rows the journal does not hold: a whole repetition and a row cut off by a kill.
  HistoryRowWriter rows(0.25);
  AppendRepetitionCsvs(Repetition(3), rows, (dir / "errors.csv").string(),
                       (dir / "history.csv").string());
  std::ofstream(dir / "errors.csv", std::ios::app) << "4,0,0x1.";
  std::ofstream(dir / "history.csv", std::ios::app) << "4,0,0,0,";

  RunFolder folder(dir.string());
  const RunFolder::Beginning beginning = folder.Begin(TheRun(), kLabels);
  EXPECT_FALSE(beginning.completed);
  EXPECT_EQ(beginning.record.repetitions.size(), 2u);
  EXPECT_EQ(folder.recorded(), 2);
  const Straight truth = RecordedStraight(2);
  EXPECT_EQ(Contents(dir / "errors.csv"), truth.errors);
  EXPECT_EQ(Contents(dir / "history.csv"), truth.history);

  // Going on from there gives what a run never interrupted gives; the rows the CSVs hold
  // already are not appended again.
  EXPECT_THROW(folder.AppendRows(Repetition(2)), std::logic_error);
  folder.Record(Repetition(3));
  const Straight three = RecordedStraight(3);
  EXPECT_EQ(Contents(dir / "errors.csv"), three.errors);
  EXPECT_EQ(Contents(dir / "history.csv"), three.history);
}

TEST(RunFolderTest, AResumedJournalsCsvsGetBackTheRowsTheyMissed) {
  test::FreshDir dir("run_folder_behind");
  RecordAndDie(dir, 3);
  // A coordinator killed after the journal's block and before (or during) its rows; and a
  // history.csv lost altogether.
  const Straight one = RecordedStraight(1);
  std::ofstream(dir / "errors.csv", std::ios::trunc) << one.errors << "2,0,";
  fs::remove(dir / "history.csv");

  RunFolder folder(dir.string());
  const RunFolder::Beginning beginning = folder.Begin(TheRun(), kLabels);
  ASSERT_EQ(beginning.record.repetitions.size(), 3u);
  EXPECT_EQ(beginning.record.repetitions[2][1].rep, 3);
  EXPECT_EQ(beginning.record.sample_time, 0.25);
  EXPECT_EQ(beginning.record.num_axes, 2);
  const Straight truth = RecordedStraight(3);
  EXPECT_EQ(Contents(dir / "errors.csv"), truth.errors);
  EXPECT_EQ(Contents(dir / "history.csv"), truth.history);
}

TEST(RunFolderTest, AJournalOfNoRepetitionLeavesNoCsvs) {
  test::FreshDir dir("run_folder_none");
  RecordAndDie(dir, 0);
  std::ofstream(dir / "errors.csv") << "rep,axis,max_abs_error,rms_error,misses\n1,0,0x1";
  std::ofstream(dir / "history.csv") << "rep,axis,k,t,y_desired,y,error,u,held\n";
  RunFolder folder(dir.string());
  EXPECT_TRUE(folder.Begin(TheRun(), kLabels).record.repetitions.empty());
  EXPECT_FALSE(fs::exists(dir / "errors.csv"));
  EXPECT_FALSE(fs::exists(dir / "history.csv"));
  EXPECT_TRUE(fs::exists(dir / "coordinator.journal"));
}

TEST(RunFolderTest, AnInterruptedRunKeepsItsJournal) {
  test::FreshDir dir("run_folder_interrupted");
  {
    RunFolder folder(dir.string());
    folder.Begin(TheRun(), kLabels);
    folder.Record(Repetition(1));
    folder.End(PlantRunStats{}, /*finished=*/false, 130);
  }
  EXPECT_TRUE(fs::exists(dir / "coordinator.journal"));
  EXPECT_FALSE(fs::exists(dir / "coordinator.completed"));
  EXPECT_TRUE(fs::exists(dir / "plant_stats.csv"));
  RunFolder again(dir.string());
  EXPECT_EQ(again.Begin(TheRun(0), kLabels).record.repetitions.size(), 1u);
  EXPECT_EQ(again.run().session, 41) << "the journal's session";
  EXPECT_NE(again.ResumeHint().find("start the coordinator again"), std::string::npos);
  EXPECT_NE(again.ResumeHint().find((dir / "coordinator.journal").string()), std::string::npos);
}

TEST(RunFolderTest, ARunEndedWithoutRepetitionsWritesNoStats) {
  test::FreshDir dir("run_folder_empty_end");
  RunFolder folder(dir.string());
  folder.Begin(TheRun(), kLabels);
  folder.End(PlantRunStats{}, /*finished=*/false, 1);
  EXPECT_FALSE(fs::exists(dir / "plant_stats.csv"));
  EXPECT_TRUE(fs::exists(dir / "coordinator.journal"));
}

// Ends the run of repetitions 1..n on its own terms (exit `exit_code`).
void CompleteRun(const fs::path& dir, int n, int exit_code) {
  RunFolder folder(dir.string());
  folder.Begin(TheRun(), kLabels);
  for (int rep = 1; rep <= n; ++rep) folder.Record(Repetition(rep));
  PlantRunStats stats;
  stats.mode = "lockstep";
  stats.retransmissions = 3;
  folder.End(stats, /*finished=*/true, exit_code);
}

TEST(RunFolderTest, ACompletedRunIsLeftAsItIs) {
  test::FreshDir dir("run_folder_completed");
  CompleteRun(dir, 3, 4);  // stopped early by a limit
  EXPECT_FALSE(fs::exists(dir / "coordinator.journal"));
  ASSERT_TRUE(fs::exists(dir / "coordinator.completed"));
  EXPECT_NE(Contents(dir / "plant_stats.csv").find("lockstep"), std::string::npos);
  const std::map<std::string, std::string> before = Files(dir);

  RunFolder folder(dir.string());
  const RunFolder::Beginning beginning = folder.Begin(TheRun(0), kLabels);
  ASSERT_TRUE(beginning.completed);
  EXPECT_EQ(beginning.completed->repetitions, 3);
  EXPECT_EQ(beginning.completed->exit_code, 4);
  EXPECT_EQ(beginning.completed->run.session, 41);
  EXPECT_TRUE(beginning.record.repetitions.empty());
  EXPECT_EQ(Files(dir), before) << "every file as it was, no journal made";
  EXPECT_EQ(folder.CompletedNote(*beginning.completed, kRepetitions),
            dir.string() + " holds this run, completed (3 of 4 repetitions, stopped early with "
            "exit 4, " + (dir / "coordinator.completed").string() + "): its results are left "
            "as they are; to run it again, add --force (deletes them)");
  EXPECT_THROW(folder.run(), std::logic_error);
  EXPECT_THROW(folder.Record(Repetition(4)), std::logic_error);
}

TEST(RunFolderTest, ACompletedRecordOfAnotherRunIsRefused) {
  test::FreshDir dir("run_folder_completed_other");
  CompleteRun(dir, 2, 0);
  const std::map<std::string, std::string> before = Files(dir);
  RunFolder folder(dir.string());
  RunSpec other = TheRun();
  other.steps = kSteps + 1;
  EXPECT_THROW(folder.Begin(other, kLabels), RunJournalError);
  EXPECT_EQ(Files(dir), before);
}

TEST(RunFolderTest, ForceDeletesACompletedRunAndRunsAfresh) {
  test::FreshDir dir("run_folder_force");
  CompleteRun(dir, 4, 0);
  std::ofstream(dir / "error_history_axis0.svg") << "<svg/>";
  std::ofstream(dir / "notes.txt") << "mine";
  RunFolder folder(dir.string());
  EXPECT_EQ(folder.Clear(),
            (std::vector<std::string>{"axes.csv", "coordinator.completed",
                                      "error_history_axis0.svg", "errors.csv", "history.csv",
                                      "plant_stats.csv"}));
  const RunFolder::Beginning beginning = folder.Begin(TheRun(), kLabels);
  EXPECT_FALSE(beginning.completed);
  EXPECT_TRUE(beginning.record.repetitions.empty());
  EXPECT_EQ(Files(dir).size(), 3u) << "notes.txt, the new journal and axes.csv";
  EXPECT_EQ(Contents(dir / "notes.txt"), "mine");
  EXPECT_TRUE(fs::exists(dir / "coordinator.journal"));
  folder.Record(Repetition(1));
  EXPECT_EQ(Contents(dir / "errors.csv"), RecordedStraight(1).errors);
}

TEST(RunFolderTest, ResultsWithoutAJournalAreRefusedAndKept) {
  test::FreshDir dir("run_folder_foreign");
  std::ofstream(dir / "history.csv") << "someone else's";
  RunFolder folder(dir.string());
  try {
    folder.Begin(TheRun(), kLabels);
    FAIL() << "results without a journal were taken over";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "history.csv").string() + ": results of another run (no "
              "coordinator.journal beside them); give another --out, or add --force to delete "
              "them and run here");
  }
  EXPECT_EQ(Files(dir), (std::map<std::string, std::string>{{"history.csv", "someone else's"}}));
}

TEST(RunFolderTest, AJournalOfAnotherRunIsRefusedAndKept) {
  test::FreshDir dir("run_folder_other_journal");
  RecordAndDie(dir, 1);
  const std::map<std::string, std::string> before = Files(dir);
  RunFolder folder(dir.string());
  EXPECT_THROW(folder.Begin(TheRun(99), kLabels), RunJournalError);
  EXPECT_EQ(Files(dir), before);
}

}  // namespace
}  // namespace dlc
