#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dlc/common/axis_label.h"
#include "dlc/common/axis_report.h"
#include "dlc/records/history_rows.h"
#include "dlc/records/run_journal.h"
#include "dlc/records/run_record.h"
#include "dlc/records/run_spec.h"
#include "dlc/storage/folder_lock.h"

namespace dlc {

/// The files a run leaves in its output folder (--out of the coordinator, `dlc simulate` and
/// `dlc launch`), so that a run asked to start afresh (--force) deletes exactly those of an
/// earlier run, stale plots of more axes included, and nothing else.

/// True for a file name a run writes in its --out: errors.csv, history.csv, plant_stats.csv,
/// axes.csv,
/// the coordinator's journal and its completed record, the plots (*.svg, *.png), and a probe
/// file FolderLock left when killed while it probed.
bool IsRunResultName(const std::string& name);

/// True when `dir` holds a run's results: errors.csv, history.csv, a journal or a completed
/// record (what a new run there would overwrite or be mistaken for).
bool HoldsRunResults(const std::string& dir);

/// Deletes every file of `dir` that IsRunResultName() and returns their names, sorted.
/// Throws std::runtime_error naming the file and errno when one cannot be deleted.
std::vector<std::string> DeleteRunResults(const std::string& dir);

/// The coordinator's --out folder through one run: claimed, what an earlier run left there
/// dealt with, the journal resumed, every repetition recorded, and the run ended. It holds the
/// folder's policy, so that the coordinator's main only wires:
///   - a folder holding this run, completed (coordinator.completed), is left as it is;
///   - --force deletes an earlier run's files first (Clear());
///   - results without a journal are another run's: refused, never deleted unasked;
///   - a journal is resumed (RunJournal), and errors.csv and history.csv are rewritten to hold
///     exactly its repetitions: rows of a killed coordinator's cut-off write, or of a
///     repetition the journal never recorded, go; rows the CSVs missed come back.
/// Each repetition goes to the journal (durably: RecordInJournal()) and then to the CSVs
/// (AppendRows(); Record() does both): the journal is ahead of the CSVs or level, never behind.
class RunFolder {
 public:
  /// Claims `dir` (FolderLock, named "--out" in its messages), creating it if needed; nothing
  /// of it is read or deleted before. Throws FolderLockError when another process holds it or
  /// it cannot be written.
  explicit RunFolder(std::string dir);

  /// For --force, before Begin(): deletes the files of an earlier run (DeleteRunResults())
  /// and returns their names, sorted. Throws as DeleteRunResults().
  std::vector<std::string> Clear();

  /// What Begin() found and did.
  struct Beginning {
    /// Set when the folder holds this run, completed: nothing else was done (no journal is
    /// open, the results are as they were).
    std::optional<RunJournal::Completed> completed;
    /// Otherwise the repetitions the journal held (none for a new run), which errors.csv and
    /// history.csv now hold (both deleted when there are none); sample_time, num_axes and
    /// axis_labels those of the run.
    RunRecord record;
  };

  /// Begins `run` (run.session 0: the journal's, or a new one) in the folder, as the class
  /// says; writes axes.csv (`labels`, for `dlc plot`). Precondition: called once. Throws
  /// std::runtime_error for results without a journal (nothing deleted), RunJournalError for
  /// a journal or completed record of another run or damaged, DurableFileError or
  /// std::runtime_error (naming the file and errno) when a file cannot be read or written.
  Beginning Begin(const RunSpec& run, const std::vector<AxisLabel>& labels);

  /// The run, with its session. Precondition: Begin() found no completed run.
  const RunSpec& run() const { return journal().run(); }
  /// How many repetitions are recorded. Precondition: as run().
  int recorded() const { return journal().size(); }

  /// Records one repetition's reports (by axis) durably in the journal: all a resumed
  /// coordinator needs of it. Precondition: as run(), and as RunJournal::Append().
  void RecordInJournal(const std::vector<AxisRepetitionReport>& reports);
  /// Appends one repetition's rows to errors.csv and history.csv. Preconditions: as run(); the
  /// repetition is the one after the last appended (std::logic_error otherwise, nothing
  /// appended) and RecordInJournal() has returned for it. May run on another thread than
  /// RecordInJournal() (of a later repetition), never at the same time as another AppendRows().
  void AppendRows(const std::vector<AxisRepetitionReport>& reports);
  /// RecordInJournal(), then AppendRows().
  void Record(const std::vector<AxisRepetitionReport>& reports);

  /// Ends the run with `exit_code`: plant_stats.csv (`stats`) when any repetition was
  /// recorded, the CSVs synced; and when it ended on its own terms (`finished`: all
  /// repetitions, the tolerance, a limit) the journal gives way to coordinator.completed
  /// (RunJournal::Complete()). Interrupted or failed, the journal stays to be resumed.
  /// Precondition: as run().
  void End(const PlantRunStats& stats, bool finished, int exit_code);

  /// How an interrupted run goes on: started by hand, start the coordinator again; under
  /// `dlc launch` (which handed its --out down, FolderLock::inherited()), dlc launch --resume.
  std::string ResumeHint() const;
  /// The line for a folder holding this run, completed, of `total` repetitions (Begin()'s
  /// `completed`): what it holds and that --force runs it again.
  std::string CompletedNote(const RunJournal::Completed& completed, int total) const;

  /// The folder (--out), as given.
  const std::string& dir() const { return dir_; }
  std::string errors_csv() const;       ///< the path of the folder's errors.csv
  std::string history_csv() const;      ///< the path of the folder's history.csv
  std::string plant_stats_csv() const;  ///< the path of the folder's plant_stats.csv
  /// The path of the coordinator's journal (RunJournal::kFileName) in the folder.
  std::string journal_path() const;

 private:
  RunJournal& journal();
  const RunJournal& journal() const;

  FolderLock lock_;  // first: claimed before anything of the folder is touched
  std::string dir_;
  std::optional<RunJournal> journal_;  // from Begin(), unless the run was completed
  std::optional<HistoryRowWriter> history_rows_;  // from Begin(), like journal_
  int rows_appended_ = 0;  // repetitions the CSVs hold: AppendRows()'s alone, not the journal's
};

}  // namespace dlc
