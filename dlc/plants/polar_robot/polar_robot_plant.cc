#include "dlc/plants/polar_robot/polar_robot_plant.h"

#include <sstream>
#include <string>
#include <utility>

#include "dlc/common/text_format.h"

namespace dlc {

PolarRobotPlant::PolarRobotPlant(const PolarRobotSpec& spec, Trajectory r_desired,
                                 Trajectory theta_desired, double sample_time, int steps)
    : Plant(sample_time, steps),
      dynamics_(spec, std::move(r_desired), std::move(theta_desired)),
      model_(spec.model),
      tolerance_(spec.integration_tolerance) {
  if (!(sample_time > 0.0)) {
    throw ScenarioError("sample_time: must be > 0 (got " + FormatNumber(sample_time) + ")");
  }
  if (steps < 1) {
    throw ScenarioError("duration: the maneuver must hold at least one sample (got " +
                        std::to_string(steps) + " steps)");
  }
  if (!(tolerance_ > 0.0 && tolerance_ < 1e-3)) {
    throw ScenarioError("plant.integration_tolerance: must be in (0, 1e-3) (got " +
                        FormatNumber(tolerance_) + "); the default is 1e-11");
  }
  const ContinuousLtvSystem linearization = [this](double t) { return dynamics_.Linearization(t); };
  sampled_.reserve(steps);
  for (int k = 0; k < steps; ++k) {
    sampled_.push_back(
        DiscretizeZeroOrderHold(linearization, k * sample_time, (k + 1) * sample_time, tolerance_));
  }
  DoReset();
}

std::vector<JointMeasurement> PolarRobotPlant::DoMeasure() const {
  const Eigen::Vector4d x =
      model_ == PolarRobotSpec::Model::kNonlinear
          ? x_
          : Eigen::Vector4d(dynamics_.DesiredState(step() * sample_time()) + x_);
  return {{x(0), x(1)}, {x(2), x(3)}};
}

SampledLinearModel PolarRobotPlant::Linearize(OutputKind output) const {
  SampledLinearModel model;
  for (const AffineLinearMap& sample : sampled_) {
    model.A.push_back(sample.A);
    model.B.push_back(sample.B);
  }
  model.C = OutputMatrix(output);
  return model;
}

Eigen::MatrixXd PolarRobotPlant::FirstStepInfluence(OutputKind output) const {
  return OutputMatrix(output) * sampled_.front().B;  // steps >= 1: the constructor checks it
}

Eigen::MatrixXd PolarRobotPlant::OutputMatrix(OutputKind output) {
  const int offset = output == OutputKind::kPosition ? 0 : 1;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2, 4);
  C(0, offset) = 1.0;      // r or ṙ
  C(1, 2 + offset) = 1.0;  // θ or θ̇
  return C;
}

void PolarRobotPlant::DoReset() {
  x_ = model_ == PolarRobotSpec::Model::kNonlinear ? Eigen::Vector4d(dynamics_.DesiredState(0.0))
                                                   : Eigen::Vector4d::Zero();
}

void PolarRobotPlant::DoStep(const Eigen::VectorXd& input) {
  const int k = step();
  if (model_ == PolarRobotSpec::Model::kNonlinear) {
    const Eigen::Vector2d held = input;
    x_ = dynamics_.Integrate(
        x_, k * sample_time(), (k + 1) * sample_time(), [&held](double) { return held; },
        tolerance_);
  } else {
    const AffineLinearMap& sample = sampled_[k];
    x_ = sample.A * x_ + sample.B * input + sample.w;
  }
}

}  // namespace dlc
