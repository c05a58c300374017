#include "dlc/common/output_kind.h"

#include <stdexcept>

namespace dlc {

OutputKind ParseOutputKind(const std::string& name) {
  if (name == "position") return OutputKind::kPosition;
  if (name == "velocity") return OutputKind::kVelocity;
  throw std::invalid_argument("unknown output '" + name + "': use position or velocity");
}

std::string ToString(OutputKind kind) {
  return kind == OutputKind::kPosition ? "position" : "velocity";
}

double SelectOutput(const JointMeasurement& measurement, OutputKind kind) {
  return kind == OutputKind::kPosition ? measurement.position : measurement.velocity;
}

}  // namespace dlc
