#pragma once

#include <string>

namespace dlc {

/// Which joint variable an axis learns to track.
enum class OutputKind { kPosition, kVelocity };

/// "position" | "velocity"; throws std::invalid_argument otherwise.
OutputKind ParseOutputKind(const std::string& name);
/// "position" or "velocity": what ParseOutputKind reads.
std::string ToString(OutputKind kind);

/// One joint's measurement at a sample. velocity is NaN when the plant has no velocity output.
struct JointMeasurement {
  double position = 0.0;  ///< the measured position (y_i for a coupled LTI plant)
  double velocity = 0.0;  ///< its rate of change (unit per second), or NaN
};

/// The measured value an axis learns from.
double SelectOutput(const JointMeasurement& measurement, OutputKind kind);

}  // namespace dlc
