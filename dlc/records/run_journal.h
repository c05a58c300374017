#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dlc/common/axis_report.h"
#include "dlc/records/run_spec.h"

namespace dlc {

/// The name of the coordinator's journal (RunJournal) in its --out folder.
inline constexpr char kRunJournalFileName[] = "coordinator.journal";
/// The record a completed run leaves in its place (RunJournal::Complete()).
inline constexpr char kRunCompletedFileName[] = "coordinator.completed";

/// The coordinator's durable state, DIR/coordinator.journal (DIR is its --out), so that a
/// coordinator killed in the middle of a run and started again with the same arguments resumes
/// it: the same session, from the first repetition not fully recorded, with the same results.
///
/// The file is a sequence of checksummed blocks, each a record of dlc/storage/record_format.h
/// (its lines, "checksum <hex>", "end"):
///   the run's block   session, axes, p, T, mode, repetitions, tolerance and limits; written
///                     atomically (WriteFileAtomically) when the journal is created;
///   one per repetition every axis's report (rep, axis, max|e|, rms, y*, y, u as applied, held),
///                     appended once the repetition's last report is in (the coordinator: once
///                     the next START is out, on its journal's thread; docs/protocol.md §5.4
///                     says why a crash loses nothing) and made durable (fdatasync) by Append()
///                     before it returns.
/// Every double is stored losslessly (a scalar as FormatHexFloat's text, a vector's values as
/// their bytes; a NaN's payload too). A kill while a block is appended leaves a block without
/// its "end" line (FindRecordEnd finds none): it was never recorded, so it is cut off
/// when the journal is opened again (that repetition is run or reported again). A complete
/// block whose checksum or contents are wrong, a header that is not this format's, or a run
/// block of another run (another session, p, T, mode, ...) is refused: RunJournalError naming
/// the file (and the line) and the fix.
/// Only the repetitions the coordinator has all the reports of are kept: the agents answer a
/// repeated END with the report they saved, so the reports of the repetition being ended need
/// not be.
class RunJournal {
 public:
  using Run = RunSpec;  ///< the run a journal records
  /// Reports by repetition, then by axis: [rep-1][axis].
  using Repetitions = std::vector<std::vector<AxisRepetitionReport>>;

  /// The journal's name in the coordinator's --out folder.
  static constexpr const char* kFileName = kRunJournalFileName;

  /// Opens `path` for `run`; run.session == 0 (no --session) means the journal's session, or a
  /// new one (NewSessionId()) for a new journal. When `path` does not exist it is created with
  /// the run's block. When it exists it is read: the run it records must be `run` (sessions
  /// aside when run.session is 0); its repetitions are kept (recorded()) and a cut-off last
  /// block is removed from the file. Throws RunJournalError when it is foreign or damaged, DurableFileError when it
  /// cannot be read or written.
  RunJournal(std::string path, Run run);

  /// The run, with its session (the journal's when run.session was 0).
  const Run& run() const { return run_; }
  /// The repetitions the file held when it was opened, [rep-1][axis].
  const Repetitions& recorded() const { return recorded_; }
  /// Moves recorded() out (to the resuming coordinator, which keeps every repetition anyway).
  Repetitions TakeRecorded() { return std::move(recorded_); }
  /// How many repetitions are recorded: those found when opened and those appended since.
  int size() const { return size_; }
  const std::string& path() const { return path_; }  ///< the journal file

  /// Appends one repetition's reports, durably (written, then fdatasync). Precondition:
  /// reports.size() == num_axes, by axis, all of repetition size() + 1 (std::invalid_argument
  /// otherwise, nothing written).
  void Append(const std::vector<AxisRepetitionReport>& reports);

  /// The run has ended on its own terms (all repetitions, the tolerance or a limit) with
  /// `exit_code` and its results are written: records so in `<folder>/coordinator.completed`
  /// (the run's block and a block "completed <repetitions> exit <code>", written atomically),
  /// then deletes the journal (Remove()). A coordinator started again on the folder finds the
  /// record (FindCompleted()) and leaves the results alone instead of running again.
  void Complete(int exit_code);

  /// Deletes the journal file (nothing when it is gone already).
  void Remove();

  /// What coordinator.completed says.
  struct Completed {
    Run run;              ///< with its session
    int repetitions = 0;  ///< how many were recorded
    int exit_code = 0;    ///< the coordinator's, when it completed
    std::string path;     ///< the record's file
  };
  /// The completed run recorded beside the journal `journal_path` (Complete()), or nullopt when
  /// there is none. Throws RunJournalError when it is of another run than `run` (sessions aside
  /// when run.session is 0) or damaged, naming the file and the ways on (another --out, or
  /// --force).
  static std::optional<Completed> FindCompleted(const std::string& journal_path, const Run& run);

  /// The run the journal at `path` records (its first block, with its session): for a launcher
  /// that starts every process of an interrupted run again with its session. Throws
  /// RunJournalError when the file is missing, not a journal or damaged.
  static Run RecordedRun(const std::string& path);

 private:
  std::string path_;
  Run run_;
  Repetitions recorded_;
  int size_ = 0;
};

/// A journal that is not this run's, or damaged: what() says which file, what is wrong and how
/// to go on.
class RunJournalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dlc
