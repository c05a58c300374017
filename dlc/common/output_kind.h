#pragma once

#include <string>

namespace dlc {

/// Which joint variable an axis learns to track.
enum class OutputKind { kPosition, kVelocity };

/// "position" | "velocity"; throws std::invalid_argument otherwise.
OutputKind ParseOutputKind(const std::string& name);
std::string ToString(OutputKind kind);

/// One joint's measurement at a sample. velocity is NaN when the plant has no velocity output.
struct JointMeasurement {
  double position = 0.0;
  double velocity = 0.0;
};

/// The measured value an axis learns from.
double SelectOutput(const JointMeasurement& measurement, OutputKind kind);

}  // namespace dlc
