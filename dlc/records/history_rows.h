#pragma once

#include <vector>

#include "dlc/common/axis_report.h"
#include "dlc/common/formatted_vector_cache.h"
#include "dlc/common/text_buffer.h"

namespace dlc {

/// Writes history.csv's rows (`rep,axis,k,t,y_desired,y,error,u,held`), repetition after
/// repetition, formatting the columns that repeat only once: the time t = k·T and each axis's
/// y*, the same in every repetition of a run, are texts kept in FormattedVectorCaches (reused
/// only for values of the very same bits). Every number is TextBuffer's shortest round-trip
/// form, so the rows are the same text as when each number is formatted anew.
class HistoryRowWriter {
 public:
  /// Rows of a run of sample time `sample_time` (t = k * sample_time).
  explicit HistoryRowWriter(double sample_time);

  /// Appends the rows of one repetition's reports (each axis's k = 0..p; u and held empty at
  /// k = p) to `out`. Precondition: every report has p inputs, p + 1 desired and output
  /// samples, and p held flags or none (what WriteHistoryCsv checks).
  void Append(const std::vector<AxisRepetitionReport>& reports, TextBuffer& out);

 private:
  double sample_time_;
  std::vector<double> times_;               // t(k) of the report being written
  FormattedVectorCache time_texts_;         // of t(k)
  std::vector<FormattedVectorCache> desired_texts_;  // of each axis's y*, by report.axis
};

}  // namespace dlc
