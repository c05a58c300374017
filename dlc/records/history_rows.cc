#include "dlc/records/history_rows.h"

#include <charconv>
#include <cstddef>
#include <cstring>
#include <string_view>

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
    // Each row is put together on the stack and appended whole: one append a row, not one a
    // field. Room for its widest: "rep,axis," and k (two ints and one), five numbers, the flag
    // and the commas.
    char row[64 + 7 * kNumberTextCapacity];
    for (int k = 0; k <= p; ++k) {
      char* at = row;
      const auto put = [&at](std::string_view text) {
        std::memcpy(at, text.data(), text.size());
        at += text.size();
      };
      put(rep_axis);
      at = std::to_chars(at, at + 12, k).ptr;
      *at++ = ',';
      put(times.value(k));
      *at++ = ',';
      put(desired.value(k));
      *at++ = ',';
      at = WriteShortest(report.output(k), at);
      *at++ = ',';
      at = WriteShortest(report.desired(k) - report.output(k), at);
      *at++ = ',';
      if (k < p) {
        at = WriteShortest(report.input(k), at);
        *at++ = ',';
        at = std::to_chars(at, at + 4, report.held.empty() ? 0 : int{report.held[k]}).ptr;
      } else {
        *at++ = ',';
      }
      *at++ = '\n';
      out << std::string_view(row, static_cast<std::size_t>(at - row));
    }
  }
}

}  // namespace dlc
