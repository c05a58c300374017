#pragma once

#include <functional>

#include <Eigen/Dense>

#include "dlc/scenario/scenario.h"
#include "dlc/scenario/trajectory.h"
#include "dlc/plants/ltv_discretization.h"

namespace dlc {

/// The polar robot of paper-spec §4 in continuous time, with its joint PD servos closed around
/// the desired trajectory x*(t) = [r*, ṙ*, θ*, θ̇*](t). State x = [r, ṙ, θ, θ̇]; the learning
/// input u = [u0 (force on r, N), u1 (torque on θ, N·m)] adds to the servo outputs:
///   (mB + mL) r̈ − S(r) θ̇² = F,          F = −kp_r (r − r*) − kd_r (ṙ − ṙ*) + u0,
///   J(r) θ̈ + 2 S(r) ṙ θ̇ = M,            M = −kp_θ (θ − θ*) − kd_θ (θ̇ − θ̇*) + u1,
/// with S(r) = mB r + mL (r + ℓ) and J(r) = I3 + mB r² + mL (r + ℓ)². The plane is horizontal:
/// no gravity term.
class PolarRobotDynamics {
 public:
  using State = Eigen::Vector4d;  ///< [r, ṙ, θ, θ̇] (m, m/s, rad, rad/s)
  using Input = Eigen::Vector2d;  ///< [u0 (N), u1 (N·m)]
  /// The learning input as a function of time (a zero-order hold is a constant one).
  using InputSignal = std::function<Input(double t)>;

  /// Throws ScenarioError naming the key unless mB > 0, mL >= 0 and I3 > 0.
  PolarRobotDynamics(const PolarRobotSpec& spec, Trajectory r_desired, Trajectory theta_desired);

  /// ẋ = f(t, x, u) of the closed loop.
  State Derivative(double t, const State& x, const Input& u) const;

  /// x*(t), the desired state at time `t` [s].
  State DesiredState(double t) const;
  /// ẋ*(t), the time derivative of DesiredState.
  State DesiredStateDerivative(double t) const;

  /// u*(t): the learning input that keeps the robot exactly on x*(t) (inverse dynamics, the
  /// left-hand sides of the equations of motion along the desired motion). The servos then
  /// exert nothing.
  Input DesiredInput(double t) const;

  /// The linearization about the desired motion, in the deviation δx = x − x*(t):
  ///   δẋ = A_c(t) δx + B_c(t) u + w_c(t),
  /// with A_c = ∂f/∂x and B_c = ∂f/∂u at (x*(t), u*(t)), the point where the equations of
  /// motion balance (as in the paper's eq. 33), and the repetitive disturbance
  /// w_c(t) = f(t, x*(t), 0) − ẋ*(t) = −B_c(t) u*(t). Exact to first order in (δx, u − u*).
  AffineLinearMap Linearization(double t) const;

  /// Integrates the closed loop from state x at t0 to t1 with adaptive Dormand–Prince, absolute
  /// and relative tolerance `tolerance`. Precondition: t1 >= t0, tolerance > 0.
  State Integrate(const State& x, double t0, double t1, const InputSignal& input,
                  double tolerance) const;

  double radial_mass() const { return mass_base_ + mass_load_; }  ///< mB + mL
  double first_moment(double r) const;                            ///< S(r)
  double inertia(double r) const;                                 ///< J(r)

 private:
  double mass_base_, mass_load_, load_offset_, base_inertia_;  // mB, mL, ℓ, I3
  double kp_r_, kd_r_, kp_theta_, kd_theta_;
  Trajectory r_desired_, theta_desired_;
};

}  // namespace dlc
