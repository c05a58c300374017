#include "dlc/common/tracking_error.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dlc {

Eigen::VectorXd TrackingError(const Eigen::VectorXd& desired, const Eigen::VectorXd& output) {
  if (desired.size() < 2 || output.size() != desired.size()) {
    throw std::invalid_argument("tracking error: desired has " + std::to_string(desired.size()) +
                                " samples, output " + std::to_string(output.size()) +
                                "; both need p + 1 >= 2 (k = 0..p)");
  }
  const Eigen::Index p = desired.size() - 1;
  return desired.tail(p) - output.tail(p);
}

ErrorNorms ErrorNormsOf(const Eigen::VectorXd& error) {
  if (error.size() == 0) throw std::invalid_argument("tracking error: no samples");
  ErrorNorms norms;
  norms.max_abs = error.cwiseAbs().maxCoeff();
  norms.rms = std::sqrt(error.squaredNorm() / static_cast<double>(error.size()));
  return norms;
}

}  // namespace dlc
