#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "dlc/common/axis_report.h"

namespace dlc {

/// Where a run stops because learning is running away (scenario keys limits.max_error and
/// limits.max_input): without a limit a diverging gain ran on to max|e| 6.9e18 and ended with
/// exit 0. 0 means no limit.
struct RunLimits {
  double max_error = 0.0;  ///< largest max|e| any axis may reach in a repetition
  double max_input = 0.0;  ///< largest |u(k)| any axis may apply in a repetition

  /// True when either limit is set.
  bool any() const { return max_error > 0.0 || max_input > 0.0; }
};

/// One line naming the first axis of `reports` (one repetition, by axis) whose max|e| or
/// largest |u(k)| is beyond `limits`, the value, the limit and the fix; empty when none is.
/// The in-process study and the coordinator stop a run on it alike.
std::string LimitExceeded(const std::vector<AxisRepetitionReport>& reports,
                          const RunLimits& limits);

/// One line naming the first axis of `reports` whose report holds a number that is not finite
/// (max|e|, rms, y*, y or the applied u: learning ran past what a double holds), what it is,
/// and the fix; empty when every number is finite. A run stops on it at once (dlc simulate, the
/// coordinator, the agent), keeping only the repetitions before, which dlc plot can read.
std::string NonFiniteIn(const std::vector<AxisRepetitionReport>& reports);

/// The same line for the input `next_input` an axis learned for repetition `rep` + 1 from
/// repetition `rep`; empty when it is finite.
std::string NonFiniteNextInput(int rep, int axis, const Eigen::VectorXd& next_input);

/// One line saying why a run of `repetitions` ends early at `last` (one repetition's reports):
/// "stopped at repetition 28 of 51: every axis's max|e| is below tolerance 0.001 (the largest
/// 9.9e-04, axis 1)"; empty when `last` does not end it there (tolerance 0, an axis at or above
/// it, or `last` is the final repetition).
std::string StoppedAtTolerance(const std::vector<AxisRepetitionReport>& last, int repetitions,
                               double tolerance);

}  // namespace dlc
