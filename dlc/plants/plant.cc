#include "dlc/plants/plant.h"

#include <stdexcept>
#include <string>

namespace dlc {

Eigen::MatrixXd Plant::FirstStepInfluence(OutputKind output) const {
  const SampledLinearModel model = Linearize(output);
  if (model.steps() == 0) return Eigen::MatrixXd(0, 0);
  return model.C * model.B.front();
}

void Plant::Reset() {
  DoReset();
  step_ = 0;
}

void Plant::Step(const Eigen::VectorXd& input) {
  if (input.size() != num_axes()) {
    throw std::invalid_argument("Plant::Step: expected " + std::to_string(num_axes()) +
                                " inputs, got " + std::to_string(input.size()));
  }
  if (step_ >= steps_) {
    throw std::logic_error("Plant::Step: the maneuver has only " + std::to_string(steps_) +
                           " samples; call Reset() first");
  }
  DoStep(input);
  ++step_;
}

}  // namespace dlc
