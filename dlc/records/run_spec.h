#pragma once

#include <cstdint>

#include "dlc/common/protocol_mode.h"
#include "dlc/common/run_limits.h"

namespace dlc {

/// One run as the coordinator announces and journals it: the session, the axes, p, T, the mode,
/// how many repetitions, the tolerance and the limits. The coordinator runs it
/// (RepetitionCoordinator::Run) and its journal records it (RunJournal).
struct RunSpec {
  int64_t session = 0;  ///< non-zero, chosen at random per run
  int num_axes = 0;     ///< axes (and agents) of the run
  int steps = 0;        ///< p
  int repetitions = 0;  ///< repetitions to run unless the run stops early
  double tolerance = 0.0;  ///< stop once every axis's max|e| is below it (0: never)
  double sample_time = 0.0;  ///< T [s], announced with p in every repetition_t
  ProtocolMode mode = ProtocolMode::kLockstep;  ///< announced likewise
  /// After a repetition beyond them (LimitExceeded) the run is stopped (STOP as usual) and
  /// ends with failure() naming the axis.
  RunLimits limits;
};

}  // namespace dlc
