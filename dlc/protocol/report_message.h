#pragma once

#include <cstdint>

#include "dlc/common/axis_report.h"
#include "dlc/axis_report_t.hpp"

namespace dlc {

/// The wire form of a report (`AXIS<i>_REPORT`), as an agent publishes it.
axis_report_t ToMessage(const AxisRepetitionReport& report, int64_t session);

/// A report as the coordinator receives it; the inverse of ToMessage, bit for bit.
/// Precondition: the message is well formed (array sizes agree with their counts).
AxisRepetitionReport FromMessage(const axis_report_t& message);

}  // namespace dlc
