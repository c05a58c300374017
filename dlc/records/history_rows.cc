#include "dlc/records/history_rows.h"

#include <cstddef>

namespace dlc {

HistoryRowWriter::HistoryRowWriter(double sample_time)
    : sample_time_(sample_time), time_texts_(&WriteShortest, ',') {}

void HistoryRowWriter::Append(const std::vector<AxisRepetitionReport>& reports,
                              TextBuffer& out) {
  for (const AxisRepetitionReport& report : reports) {
    const int p = static_cast<int>(report.input.size());
    times_.resize(static_cast<std::size_t>(p) + 1);
    for (int k = 0; k <= p; ++k) times_[k] = k * sample_time_;
    const FormattedVector& times = time_texts_.Of(times_.data(), times_.size());
    const std::size_t axis = report.axis >= 0 ? static_cast<std::size_t>(report.axis) : 0;
    while (desired_texts_.size() <= axis) desired_texts_.emplace_back(&WriteShortest, ',');
    const FormattedVector& desired = desired_texts_[axis].Of(report.desired);
    // "rep,axis," begins every row of the report: written once.
    TextBuffer prefix(32);
    prefix << report.rep << ',' << report.axis << ',';
    const std::string_view rep_axis = prefix.str();
    for (int k = 0; k <= p; ++k) {
      out << rep_axis << k << ',' << times.value(k) << ',' << desired.value(k) << ','
          << report.output(k) << ',' << report.desired(k) - report.output(k) << ',';
      if (k < p) {
        out << report.input(k) << ',' << (report.held.empty() ? 0 : int{report.held[k]});
      } else {
        out << ',';
      }
      out << '\n';
    }
  }
}

}  // namespace dlc
