#include "dlc/records/run_folder.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <system_error>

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

}  // namespace dlc
