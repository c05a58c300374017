#include "dlc/protocol/report_message.h"

#include <algorithm>

namespace dlc {
namespace {

std::vector<double> ToStdVector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

Eigen::VectorXd ToEigenVector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

axis_report_t ToMessage(const AxisRepetitionReport& report, int64_t session) {
  axis_report_t message{};
  message.utime = 0;
  message.session = session;
  message.rep = report.rep;
  message.axis = report.axis;
  message.max_abs_error = report.max_abs_error;
  message.rms_error = report.rms_error;
  message.num_samples = static_cast<int32_t>(report.desired.size());
  message.desired = ToStdVector(report.desired);
  message.output = ToStdVector(report.output);
  message.num_inputs = static_cast<int32_t>(report.input.size());
  message.input = ToStdVector(report.input);
  // Always p entries on the wire (the count is num_inputs'): none held when the report has none.
  message.held = report.held.empty() ? std::vector<int8_t>(report.input.size(), 0) : report.held;
  return message;
}

AxisRepetitionReport FromMessage(const axis_report_t& message) {
  AxisRepetitionReport report;
  report.rep = message.rep;
  report.axis = message.axis;
  report.max_abs_error = message.max_abs_error;
  report.rms_error = message.rms_error;
  report.desired = ToEigenVector(message.desired);
  report.output = ToEigenVector(message.output);
  report.input = ToEigenVector(message.input);
  if (std::any_of(message.held.begin(), message.held.end(), [](int8_t h) { return h != 0; })) {
    report.held = message.held;
  }
  return report;
}

}  // namespace dlc
