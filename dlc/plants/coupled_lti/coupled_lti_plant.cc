#include "dlc/plants/coupled_lti/coupled_lti_plant.h"

#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dlc/common/text_format.h"

namespace dlc {
namespace {

std::string Shape(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

// Checks subsystem i's shapes; returns its state dimension n_i.
int ValidateSubsystem(const LtiSubsystem& s, int i) {
  const std::string key = "plant.subsystems." + std::to_string(i) + ".";
  const int n = static_cast<int>(s.A.rows());
  if (n == 0 || s.A.cols() != n) {
    throw ScenarioError(key + "A: must be square and non-empty (n_i x n_i), got " + Shape(s.A));
  }
  if (s.B.rows() != n || s.B.cols() != 1) {
    throw ScenarioError(key + "B: must be " + std::to_string(n) +
                        "x1 (states of A x one input), got " + Shape(s.B));
  }
  if (s.C.rows() != 1 || s.C.cols() != n) {
    throw ScenarioError(key + "C: must be 1x" + std::to_string(n) +
                        " (one output x states of A), got " + Shape(s.C));
  }
  return n;
}

}  // namespace

CoupledLtiPlant::CoupledLtiPlant(const CoupledLtiSpec& spec, double sample_time, int steps)
    : Plant(sample_time, steps) {
  if (spec.subsystems.empty()) {
    throw ScenarioError("plant.subsystems: a coupled_lti plant needs at least one subsystem");
  }
  const int m = static_cast<int>(spec.subsystems.size());
  std::vector<int> dims;
  int n = 0;
  for (int i = 0; i < m; ++i) {
    dims.push_back(ValidateSubsystem(spec.subsystems[i], i));
    n += dims.back();
  }

  A_ = Eigen::MatrixXd::Zero(n, n);
  B_ = Eigen::MatrixXd::Zero(n, m);
  C_ = Eigen::MatrixXd::Zero(m, n);
  for (int i = 0, offset = 0; i < m; offset += dims[i], ++i) {
    const LtiSubsystem& s = spec.subsystems[i];
    A_.block(offset, offset, dims[i], dims[i]) = s.A;
    B_.block(offset, i, dims[i], 1) = s.B;
    C_.block(i, offset, 1, dims[i]) = s.C;
  }

  const Eigen::MatrixXd& coupling = spec.coupling_matrix;
  if (coupling.size() == 0) {
    if (spec.coupling != 0.0) {
      throw ScenarioError("plant.coupling_matrix: missing, but plant.coupling = " +
                          FormatNumber(spec.coupling) + "; give a " + std::to_string(n) + "x" +
                          std::to_string(n) + " matrix or set plant.coupling=0");
    }
  } else if (coupling.rows() != n || coupling.cols() != n) {
    throw ScenarioError("plant.coupling_matrix: must be " + std::to_string(n) + "x" +
                        std::to_string(n) + " (the total state dimension), got " + Shape(coupling));
  } else {
    A_ += spec.coupling * coupling;
  }
  x_ = Eigen::VectorXd::Zero(n);
}

std::vector<JointMeasurement> CoupledLtiPlant::DoMeasure() const {
  const Eigen::VectorXd y = C_ * x_;
  std::vector<JointMeasurement> measurements(num_axes());
  for (int i = 0; i < num_axes(); ++i) {
    measurements[i].position = y(i);
    measurements[i].velocity = std::numeric_limits<double>::quiet_NaN();
  }
  return measurements;
}

namespace {

void RequirePosition(OutputKind output) {
  if (output != OutputKind::kPosition) {
    throw std::invalid_argument(
        "coupled_lti plant has no velocity output; use learning.output=position");
  }
}

}  // namespace

SampledLinearModel CoupledLtiPlant::Linearize(OutputKind output) const {
  RequirePosition(output);
  SampledLinearModel model;
  model.A.assign(steps(), A_);
  model.B.assign(steps(), B_);
  model.C = C_;
  return model;
}

Eigen::MatrixXd CoupledLtiPlant::FirstStepInfluence(OutputKind output) const {
  RequirePosition(output);
  return C_ * B_;
}

void CoupledLtiPlant::DoReset() { x_.setZero(); }

void CoupledLtiPlant::DoStep(const Eigen::VectorXd& input) { x_ = A_ * x_ + B_ * input; }

}  // namespace dlc
