#pragma once

#include <string>
#include <vector>

#include "dlc/records/run_record.h"

namespace dlc {

/// Reads back a run's folder as written by `dlc simulate`, `dlc launch` or the coordinator
/// (DIR/errors.csv and DIR/history.csv), so that its plots can be drawn again, other
/// repetitions chosen or another format, without running the study (`dlc plot`).
///
/// Every repetition gets its errors.csv row (rep, axis, max_abs_error, rms_error); only those in
/// `whole` (1-based; numbers beyond the run are skipped) also get their history: desired,
/// output, input and held, read from history.csv. The numbers are exactly those written (the
/// CSVs' shortest round-trip text), so plots drawn from the record equal the run's own.
/// sample_time is history.csv's t at k = 1. The axes' labels are DIR/axes.csv's, when the
/// folder has one (else none: the plots use the generic `y<i>`).
///
/// Throws std::runtime_error naming the file, the line and what is wrong, with the fix, when a
/// file is missing, its header is not dlc's, a row is malformed, the rows are out of order
/// (repetitions from 1, axes from 0 in each, k = 0..p in each history), or the two files
/// disagree (a repetition in one but not the other, p different between histories).
RunRecord ReadRunRecord(const std::string& dir, const std::vector<int>& whole);

/// DIR/errors.csv and, when the folder has one, DIR/axes.csv, read and checked as
/// ReadRunRecord() reads them, without the histories: every report's max_abs_error and
/// rms_error, no sample (sample_time 0). Enough to compare runs by their error per repetition
/// (`dlc plot RUN...`), and for a folder whose history.csv was left out. Throws as
/// ReadRunRecord() does for errors.csv and axes.csv.
RunRecord ReadRunErrors(const std::string& dir);

/// The number of repetitions in DIR/errors.csv (its rows over its axes), checked as
/// ReadRunRecord() checks it: for choosing `whole` (e.g. "last") before reading the histories.
int CountRepetitions(const std::string& dir);

}  // namespace dlc
