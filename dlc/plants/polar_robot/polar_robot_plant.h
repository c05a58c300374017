#pragma once

#include <vector>

#include <Eigen/Dense>

#include "dlc/scenario/scenario.h"
#include "dlc/scenario/trajectory.h"
#include "dlc/plants/ltv_discretization.h"
#include "dlc/plants/plant.h"
#include "dlc/plants/polar_robot/polar_robot_dynamics.h"

namespace dlc {

/// Example 2 (paper-spec §4): the polar robot with joint PD servos following r*(t) (axis 0) and
/// θ*(t) (axis 1); the learning inputs u0 (force) and u1 (torque) are held over each sample.
/// The robot starts on the trajectory at its initial state x*(0).
///
/// spec.model selects what Step() simulates:
///  - kNonlinear: the equations of motion, integrated over each hold interval with adaptive
///    Dormand–Prince at spec.integration_tolerance;
///  - kLinearized: δx(k+1) = A(k) δx(k) + B(k) u(k) + w(k), the exact sampled linearization
///    about the desired motion (see PolarRobotDynamics::Linearization), with δx(0) = 0.
/// Both measure absolute joint positions and velocities and return the same Linearize().
class PolarRobotPlant final : public Plant {
 public:
  /// Computes the sampled linearization A(k), B(k), w(k), k = 0 .. steps-1, once.
  /// Throws ScenarioError for a non-positive sample_time or steps, a tolerance outside
  /// (0, 1e-3), or bad masses (see PolarRobotDynamics).
  PolarRobotPlant(const PolarRobotSpec& spec, Trajectory r_desired, Trajectory theta_desired,
                  double sample_time, int steps);

  /// Two: r (axis 0) and θ (axis 1).
  int num_axes() const override { return 2; }
  bool has_velocity() const override { return true; }
  /// A(k), B(k) of the sampled linearization; C picks r and θ (kPosition) or ṙ and θ̇
  /// (kVelocity) from δx = [r−r*, ṙ−ṙ*, θ−θ*, θ̇−θ̇*].
  SampledLinearModel Linearize(OutputKind output) const override;
  /// C·B(0) from the stored first sample, without copying all p of them.
  Eigen::MatrixXd FirstStepInfluence(OutputKind output) const override;

  /// The continuous-time closed loop it simulates.
  const PolarRobotDynamics& dynamics() const { return dynamics_; }
  /// The sampled linearization with its repetitive disturbance w(k).
  const std::vector<AffineLinearMap>& sampled_linearization() const { return sampled_; }

 private:
  /// Axis 0: r [m], ṙ [m/s]; axis 1: θ [rad], θ̇ [rad/s].
  std::vector<JointMeasurement> DoMeasure() const override;
  void DoReset() override;
  void DoStep(const Eigen::VectorXd& input) override;
  // C of Linearize(output): r and θ, or ṙ and θ̇, from δx.
  static Eigen::MatrixXd OutputMatrix(OutputKind output);

  PolarRobotDynamics dynamics_;
  PolarRobotSpec::Model model_;
  double tolerance_;
  std::vector<AffineLinearMap> sampled_;
  // kNonlinear: the absolute state; kLinearized: the deviation from x*(step() * T).
  Eigen::Vector4d x_;
};

}  // namespace dlc
