#pragma once

#include <string>
#include <vector>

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

}  // namespace dlc
