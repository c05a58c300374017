#pragma once

#include <string>
#include <vector>

#include "core/axis_report.h"

namespace dlc {

/// Where a run stops because learning is running away (scenario keys `limits.*`): without a
/// limit a diverging gain ran on to max|e| 6.9e18 and ended with exit 0. 0 means no limit.
struct RunLimits {
  double max_error = 0.0;  ///< largest max|e| any axis may reach in a repetition
  double max_input = 0.0;  ///< largest |u(k)| any axis may apply in a repetition

  bool any() const { return max_error > 0.0 || max_input > 0.0; }
};

/// One line naming the first axis of `reports` (one repetition, by axis) whose max|e| or
/// largest |u(k)| is beyond `limits`, the value, the limit and the fix; empty when none is.
/// The in-process study and the coordinator stop a run on it alike.
std::string LimitExceeded(const std::vector<AxisRepetitionReport>& reports,
                          const RunLimits& limits);

}  // namespace dlc
