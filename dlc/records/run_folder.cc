#include "dlc/records/run_folder.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "dlc/records/run_journal.h"
#include "dlc/records/run_record.h"
#include "dlc/storage/folder_lock.h"

namespace dlc {

namespace fs = std::filesystem;

namespace {

bool EndsWith(const std::string& name, const std::string& suffix) {
  return name.size() >= suffix.size() &&
         name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// What a new run would overwrite or be mistaken for (the CSVs plant_stats.csv goes with).
const char* const kRecords[] = {"errors.csv", "history.csv", kRunJournalFileName,
                                kRunCompletedFileName};

}  // namespace

bool IsRunResultName(const std::string& name) {
  for (const char* record : kRecords) {
    if (name == record) return true;
  }
  return name == "plant_stats.csv" || name == kAxesCsvName || EndsWith(name, ".svg") ||
         EndsWith(name, ".png") ||
         name.rfind(FolderLock::kProbePrefix, 0) == 0;
}

bool HoldsRunResults(const std::string& dir) {
  std::error_code error;
  for (const char* record : kRecords) {
    if (fs::exists(fs::path(dir) / record, error)) return true;
  }
  return false;
}

std::vector<std::string> DeleteRunResults(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code error;
  for (fs::directory_iterator it(dir, error), end; !error && it != end; it.increment(error)) {
    std::error_code ignored;
    const std::string name = it->path().filename().string();
    if (it->is_regular_file(ignored) && IsRunResultName(name)) names.push_back(name);
  }
  if (error) throw std::runtime_error(dir + ": cannot list the folder: " + error.message());
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) {
    if (!fs::remove(fs::path(dir) / name, error) && error) {
      throw std::runtime_error((fs::path(dir) / name).string() + ": cannot delete: " +
                               error.message());
    }
  }
  return names;
}

// Claimed first: nothing of the folder is read or deleted while another process writes it.
RunFolder::RunFolder(std::string dir) : lock_(dir, "--out"), dir_(std::move(dir)) {}

std::string RunFolder::errors_csv() const { return (fs::path(dir_) / "errors.csv").string(); }
std::string RunFolder::history_csv() const { return (fs::path(dir_) / "history.csv").string(); }
std::string RunFolder::plant_stats_csv() const {
  return (fs::path(dir_) / "plant_stats.csv").string();
}
std::string RunFolder::journal_path() const {
  return (fs::path(dir_) / RunJournal::kFileName).string();
}

std::vector<std::string> RunFolder::Clear() { return DeleteRunResults(dir_); }

RunFolder::Beginning RunFolder::Begin(const RunSpec& run, const std::vector<AxisLabel>& labels) {
  if (journal_) throw std::logic_error("RunFolder: a run is begun in " + dir_ + " already");
  Beginning beginning;
  const std::string journal_file = journal_path();
  beginning.completed = RunJournal::FindCompleted(journal_file, run);
  if (beginning.completed) return beginning;
  if (!fs::exists(journal_file)) {
    // Results without a journal are no run of this coordinator's to resume: never deleted
    // unasked.
    for (const std::string& csv : {errors_csv(), history_csv()}) {
      if (fs::exists(csv)) {
        throw std::runtime_error(
            csv + ": results of another run (no " + std::string(RunJournal::kFileName) +
            " beside them); give another --out, or add --force to delete them and run here");
      }
    }
  }
  journal_.emplace(journal_file, run);
  history_rows_.emplace(run.sample_time);
  // The axes' names and units, for `dlc plot` to label the plots as this run does.
  WriteAxesCsv(labels, run.num_axes, (fs::path(dir_) / kAxesCsvName).string());
  RunRecord& record = beginning.record;
  record.sample_time = run.sample_time;
  record.num_axes = run.num_axes;
  record.axis_labels = labels;
  record.repetitions = journal_->TakeRecorded();
  rows_appended_ = static_cast<int>(record.repetitions.size());
  // The CSVs begin as the journal says: a cut-off row of a killed coordinator goes.
  if (record.repetitions.empty()) {
    fs::remove(errors_csv());
    fs::remove(history_csv());
  } else {
    WriteErrorsCsv(record, errors_csv());
    WriteHistoryCsv(record, history_csv());
  }
  return beginning;
}

RunJournal& RunFolder::journal() {
  if (!journal_) throw std::logic_error("RunFolder: no run begun in " + dir_);
  return *journal_;
}

const RunJournal& RunFolder::journal() const {
  if (!journal_) throw std::logic_error("RunFolder: no run begun in " + dir_);
  return *journal_;
}

void RunFolder::RecordInJournal(const std::vector<AxisRepetitionReport>& reports) {
  journal().Append(reports);
}

void RunFolder::AppendRows(const std::vector<AxisRepetitionReport>& reports) {
  // Not journal(): the journal may be appending the next repetition on another thread.
  if (!history_rows_) throw std::logic_error("RunFolder: no run begun in " + dir_);
  const int rep = reports.empty() ? 0 : reports.front().rep;
  if (rep != rows_appended_ + 1) {
    throw std::logic_error("RunFolder::AppendRows: rows of repetition " + std::to_string(rep) +
                           " where repetition " + std::to_string(rows_appended_ + 1) +
                           " is next");
  }
  AppendRepetitionCsvs(reports, *history_rows_, errors_csv(), history_csv());
  ++rows_appended_;
}

void RunFolder::Record(const std::vector<AxisRepetitionReport>& reports) {
  RecordInJournal(reports);  // the journal ahead of the CSVs, durably
  AppendRows(reports);
}

void RunFolder::End(const PlantRunStats& stats, bool finished, int exit_code) {
  RunJournal& run_journal = journal();
  if (run_journal.size() > 0) {
    WritePlantStatsCsv(stats, plant_stats_csv());
    // The CSVs hold every recorded repetition already (appended as they came).
    SyncFiles({errors_csv(), history_csv()});
  }
  // A run that ended on its own terms needs no resuming; one interrupted or failed keeps its
  // journal, to be resumed.
  if (finished) run_journal.Complete(exit_code);
}

std::string RunFolder::ResumeHint() const {
  const std::string journal_file = journal_path();
  if (lock_.inherited()) {
    return "run dlc launch --resume with the same arguments to continue it from " +
           journal_file;
  }
  return "start the coordinator again with the same arguments while the plant and the agents "
         "still run to resume it from " + journal_file;
}

std::string RunFolder::CompletedNote(const RunJournal::Completed& completed, int total) const {
  return dir_ + " holds this run, completed (" + std::to_string(completed.repetitions) +
         " of " + std::to_string(total) + " repetitions" +
         (completed.exit_code != 0
              ? ", stopped early with exit " + std::to_string(completed.exit_code)
              : std::string()) +
         ", " + completed.path + "): its results are left as they are; to run it again, add "
         "--force (deletes them)";
}

}  // namespace dlc
