#pragma once

#include <vector>

#include <Eigen/Dense>

#include "dlc/scenario/scenario.h"
#include "dlc/plants/plant.h"

namespace dlc {

/// Example 1 generalized (paper-spec §3): single-input single-output subsystems
/// x_i(k+1) = A_i x_i(k) + B_i u_i(k), y_i = C_i x_i, coupled only through the state matrix:
///   A = blockdiag(A_i) + coupling * coupling_matrix,  B = blockdiag(B_i),  C = blockdiag(C_i),
/// x(0) = 0. Axis i owns u_i and y_i. The plant measures positions only (y_i); it has no
/// velocity output.
class CoupledLtiPlant final : public Plant {
 public:
  /// Throws ScenarioError, naming the scenario key, when a subsystem is not SISO with square
  /// A_i, or the coupling matrix is not (total states)×(total states). An empty coupling
  /// matrix means "no coupling" and is accepted only with coupling == 0.
  CoupledLtiPlant(const CoupledLtiSpec& spec, double sample_time, int steps);

  /// The number of subsystems.
  int num_axes() const override { return static_cast<int>(C_.rows()); }
  /// N, the total state dimension (the subsystems' n_i summed).
  int num_states() const { return static_cast<int>(A_.rows()); }
  /// The coupled state matrix, N×N.
  const Eigen::MatrixXd& A() const { return A_; }
  /// blockdiag(B_i), N × num_axes().
  const Eigen::MatrixXd& B() const { return B_; }
  /// blockdiag(C_i), num_axes() × N.
  const Eigen::MatrixXd& C() const { return C_; }

  bool has_velocity() const override { return false; }
  /// The exact model, the same A, B at every step. Only OutputKind::kPosition exists.
  SampledLinearModel Linearize(OutputKind output) const override;
  /// C·B, without Linearize()'s p copies of A and B.
  Eigen::MatrixXd FirstStepInfluence(OutputKind output) const override;

 private:
  /// position = y_i, velocity = NaN.
  std::vector<JointMeasurement> DoMeasure() const override;
  void DoReset() override;
  void DoStep(const Eigen::VectorXd& input) override;

  Eigen::MatrixXd A_, B_, C_;
  Eigen::VectorXd x_;
};

}  // namespace dlc
