#include "dlc/common/run_limits.h"

#include <cmath>
#include <utility>

#include "dlc/common/text_format.h"

namespace dlc {
namespace {

constexpr char kRunsAway[] =
    "learning runs away (dlc analyze says whether it converges); lower learning.eigenvalue or "
    "the gain";

std::string Where(int rep, int axis) {
  return "repetition " + std::to_string(rep) + ", axis " + std::to_string(axis) + ": ";
}

// What is not finite in `report`, e.g. "max|e| inf", or empty.
std::string NonFiniteNumber(const AxisRepetitionReport& r) {
  const auto first_bad = [](const Eigen::VectorXd& v) {
    for (Eigen::Index k = 0; k < v.size(); ++k) {
      if (!std::isfinite(v(k))) return k;
    }
    return Eigen::Index{-1};
  };
  if (!std::isfinite(r.max_abs_error)) return "max|e| " + FormatNumber(r.max_abs_error);
  if (!std::isfinite(r.rms_error)) return "rms(e) " + FormatNumber(r.rms_error);
  for (auto [name, v] : {std::pair<const char*, const Eigen::VectorXd*>{"y", &r.output},
                         {"u", &r.input}, {"y*", &r.desired}}) {
    if (const Eigen::Index k = first_bad(*v); k >= 0) {
      return std::string(name) + "(" + std::to_string(k) + ") " + FormatNumber((*v)(k));
    }
  }
  return {};
}

}  // namespace

std::string NonFiniteIn(const std::vector<AxisRepetitionReport>& reports) {
  for (const AxisRepetitionReport& r : reports) {
    if (const std::string what = NonFiniteNumber(r); !what.empty()) {
      return Where(r.rep, r.axis) + what + " is not finite: " + kRunsAway +
             ", and set limits.max_error to stop such a run before it overflows";
    }
  }
  return {};
}

std::string NonFiniteNextInput(int rep, int axis, const Eigen::VectorXd& next_input) {
  if (next_input.allFinite()) return {};
  return Where(rep, axis) + "the input learned for repetition " + std::to_string(rep + 1) +
         " is not finite: " + kRunsAway +
         ", and set limits.max_input to stop such a run before it overflows";
}

std::string LimitExceeded(const std::vector<AxisRepetitionReport>& reports,
                          const RunLimits& limits) {
  for (const AxisRepetitionReport& r : reports) {
    const std::string where = Where(r.rep, r.axis);
    const std::string fix = std::string(": ") + kRunsAway + ", or raise the limit";
    if (limits.max_error > 0.0 && r.max_abs_error > limits.max_error) {
      return where + "max|e| " + FormatShortest(r.max_abs_error) + " is beyond limits.max_error " +
             FormatShortest(limits.max_error) + fix;
    }
    const double largest = r.input.size() > 0 ? r.input.cwiseAbs().maxCoeff() : 0.0;
    if (limits.max_input > 0.0 && largest > limits.max_input) {
      return where + "|u| " + FormatShortest(largest) + " is beyond limits.max_input " +
             FormatShortest(limits.max_input) + fix;
    }
  }
  return {};
}

std::string StoppedAtTolerance(const std::vector<AxisRepetitionReport>& last, int repetitions,
                               double tolerance) {
  if (!(tolerance > 0.0) || last.empty() || last.front().rep >= repetitions) return {};
  const AxisRepetitionReport* largest = &last.front();
  for (const AxisRepetitionReport& r : last) {
    if (!(r.max_abs_error < tolerance)) return {};
    if (r.max_abs_error > largest->max_abs_error) largest = &r;
  }
  return "stopped at repetition " + std::to_string(last.front().rep) + " of " +
         std::to_string(repetitions) + ": every axis's max|e| is below tolerance " +
         FormatNumber(tolerance) + " (the largest " + FormatNumber(largest->max_abs_error, 4) +
         ", axis " + std::to_string(largest->axis) + ")";
}

}  // namespace dlc
