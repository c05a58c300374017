#include "dlc/plants/plant.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "dlc/common/input_saturation.h"
#include "dlc/plants/plant_noise.h"

namespace dlc {

Eigen::MatrixXd Plant::FirstStepInfluence(OutputKind output) const {
  const SampledLinearModel model = Linearize(output);
  if (model.steps() == 0) return Eigen::MatrixXd(0, 0);
  return model.C * model.B.front();
}

void Plant::SetImperfections(PlantImperfections imperfections) {
  const auto check = [&](std::size_t size, const char* what) {
    if (size != 0 && size != static_cast<std::size_t>(num_axes())) {
      throw std::invalid_argument(std::string("Plant::SetImperfections: ") + what + " has " +
                                  std::to_string(size) + " values for " +
                                  std::to_string(num_axes()) + " axes");
    }
  };
  check(imperfections.output_std.size(), "output_std");
  check(imperfections.disturbance_std.size(), "disturbance_std");
  check(imperfections.load.size(), "load");
  check(imperfections.saturate_input.size(), "saturate_input");
  imperfections_ = std::move(imperfections);
}

void Plant::Reset(int repetition) {
  if (repetition < 1) {
    throw std::invalid_argument("Plant::Reset: repetitions count from 1, got " +
                                std::to_string(repetition));
  }
  repetition_ = repetition;
  DoReset();
  step_ = 0;
}

Eigen::VectorXd Plant::Saturate(const Eigen::VectorXd& input) const {
  Eigen::VectorXd applied = input;
  SaturateInPlace(applied);
  return applied;
}

void Plant::SaturateInPlace(Eigen::VectorXd& input) const {
  for (std::size_t i = 0; i < imperfections_.saturate_input.size(); ++i) {
    const auto axis = static_cast<Eigen::Index>(i);
    input(axis) = SaturateInput(input(axis), imperfections_.saturate_input[i]);
  }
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
  applied_ = input;  // no allocation after the first step: the size stays
  SaturateInPlace(applied_);
  if (imperfections_.load.empty() && imperfections_.disturbance_std.empty()) {
    DoStep(applied_);  // nothing added: the input the dynamics get is the applied one, exactly
  } else {
    // The loads act beside the actuator: the agent's applied input is the clipped one, the
    // dynamics get it plus the load of this sample and this repetition's disturbance.
    Eigen::VectorXd total = applied_;
    const double t = step_ * sample_time_;
    for (int i = 0; i < num_axes(); ++i) {
      const auto u = static_cast<std::size_t>(i);
      if (!imperfections_.load.empty() && !imperfections_.load[u].none()) {
        total(i) += imperfections_.load[u].At(t);
      }
      if (!imperfections_.disturbance_std.empty() && imperfections_.disturbance_std[u] > 0.0) {
        total(i) += imperfections_.disturbance_std[u] *
                    StandardNormal(imperfections_.seed, NoiseStream::kDisturbance, repetition_,
                                   step_, i);
      }
    }
    DoStep(total);
  }
  ++step_;
}

std::vector<JointMeasurement> Plant::Measure() const {
  std::vector<JointMeasurement> measured = DoMeasure();
  const std::vector<double>& std_dev = imperfections_.output_std;
  for (std::size_t i = 0; i < std_dev.size() && i < measured.size(); ++i) {
    if (!(std_dev[i] > 0.0)) continue;  // no noise: the exact value, bit for bit
    const double noise = std_dev[i] * StandardNormal(imperfections_.seed, NoiseStream::kMeasurement,
                                                     repetition_, step_, static_cast<int>(i));
    double& field = imperfections_.noisy_output == OutputKind::kPosition ? measured[i].position
                                                                          : measured[i].velocity;
    field += noise;
  }
  return measured;
}

}  // namespace dlc
