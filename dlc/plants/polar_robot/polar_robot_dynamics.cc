#include "dlc/plants/polar_robot/polar_robot_dynamics.h"

#include <array>
#include <sstream>
#include <string>
#include <utility>

#include <boost/numeric/odeint.hpp>

#include "dlc/common/text_format.h"

namespace dlc {
namespace {

void RequireAtLeast(double value, double bound, bool strict, const std::string& key) {
  if (strict ? !(value > bound) : !(value >= bound)) {
    throw ScenarioError("plant." + key + ": must be " + (strict ? "> " : ">= ") + FormatNumber(bound) +
                        " (got " + FormatNumber(value) + ")");
  }
}

}  // namespace

PolarRobotDynamics::PolarRobotDynamics(const PolarRobotSpec& spec, Trajectory r_desired,
                                       Trajectory theta_desired)
    : mass_base_(spec.mass_base),
      mass_load_(spec.mass_load),
      load_offset_(spec.load_offset),
      base_inertia_(spec.inertia),
      kp_r_(spec.kp_r),
      kd_r_(spec.kd_r),
      kp_theta_(spec.kp_theta),
      kd_theta_(spec.kd_theta),
      r_desired_(std::move(r_desired)),
      theta_desired_(std::move(theta_desired)) {
  RequireAtLeast(spec.mass_base, 0.0, /*strict=*/true, "mass_base");
  RequireAtLeast(spec.mass_load, 0.0, /*strict=*/false, "mass_load");  // no load is fine
  RequireAtLeast(spec.inertia, 0.0, /*strict=*/true, "inertia");
}

double PolarRobotDynamics::first_moment(double r) const {
  return mass_base_ * r + mass_load_ * (r + load_offset_);
}

double PolarRobotDynamics::inertia(double r) const {
  const double load_radius = r + load_offset_;
  return base_inertia_ + mass_base_ * r * r + mass_load_ * load_radius * load_radius;
}

PolarRobotDynamics::State PolarRobotDynamics::DesiredState(double t) const {
  return {r_desired_.Position(t), r_desired_.Velocity(t), theta_desired_.Position(t),
          theta_desired_.Velocity(t)};
}

PolarRobotDynamics::State PolarRobotDynamics::DesiredStateDerivative(double t) const {
  return {r_desired_.Velocity(t), r_desired_.Acceleration(t), theta_desired_.Velocity(t),
          theta_desired_.Acceleration(t)};
}

PolarRobotDynamics::State PolarRobotDynamics::Derivative(double t, const State& x,
                                                         const Input& u) const {
  const State e = x - DesiredState(t);
  const double force = -kp_r_ * e(0) - kd_r_ * e(1) + u(0);
  const double torque = -kp_theta_ * e(2) - kd_theta_ * e(3) + u(1);
  const double r = x(0), r_dot = x(1), theta_dot = x(3);
  const double s = first_moment(r);
  return {r_dot, (s * theta_dot * theta_dot + force) / radial_mass(), theta_dot,
          (torque - 2.0 * s * r_dot * theta_dot) / inertia(r)};
}

PolarRobotDynamics::Input PolarRobotDynamics::DesiredInput(double t) const {
  const State xd = DesiredState(t), xd_dot = DesiredStateDerivative(t);
  const double r = xd(0), r_dot = xd(1), theta_dot = xd(3);
  const double s = first_moment(r);
  return {radial_mass() * xd_dot(1) - s * theta_dot * theta_dot,
          inertia(r) * xd_dot(3) + 2.0 * s * r_dot * theta_dot};
}

AffineLinearMap PolarRobotDynamics::Linearization(double t) const {
  const State xd = DesiredState(t);
  const double r = xd(0), r_dot = xd(1), theta_dot = xd(3);
  const double m = radial_mass(), s = first_moment(r), j = inertia(r);
  // dS/dr = m and dJ/dr = 2 S. At (x*, u*) the servo torque is zero and θ̈'s numerator is
  // N = u1* − 2 S ṙ θ̇, so ∂(N/J)/∂r = (∂N/∂r) / J − N (2 S) / J².
  const double numerator = DesiredInput(t)(1) - 2.0 * s * r_dot * theta_dot;
  AffineLinearMap c;
  c.A.setZero(4, 4);
  c.A(0, 1) = 1.0;
  c.A(1, 0) = theta_dot * theta_dot - kp_r_ / m;
  c.A(1, 1) = -kd_r_ / m;
  c.A(1, 3) = 2.0 * s * theta_dot / m;
  c.A(2, 3) = 1.0;
  c.A(3, 0) = -2.0 * m * r_dot * theta_dot / j - numerator * 2.0 * s / (j * j);
  c.A(3, 1) = -2.0 * s * theta_dot / j;
  c.A(3, 2) = -kp_theta_ / j;
  c.A(3, 3) = (-kd_theta_ - 2.0 * s * r_dot) / j;
  c.B.setZero(4, 2);
  c.B(1, 0) = 1.0 / m;
  c.B(3, 1) = 1.0 / j;
  c.w = Derivative(t, xd, Input::Zero()) - DesiredStateDerivative(t);
  return c;
}

PolarRobotDynamics::State PolarRobotDynamics::Integrate(const State& x, double t0, double t1,
                                                        const InputSignal& input,
                                                        double tolerance) const {
  namespace odeint = boost::numeric::odeint;
  using OdeState = std::array<double, 4>;
  if (t1 <= t0) return x;
  OdeState z{x(0), x(1), x(2), x(3)};
  auto rhs = [&](const OdeState& z_in, OdeState& dz_out, double t) {
    const State dx = Derivative(t, Eigen::Map<const State>(z_in.data()), input(t));
    Eigen::Map<State>(dz_out.data()) = dx;
  };
  odeint::integrate_adaptive(
      odeint::make_controlled<odeint::runge_kutta_dopri5<OdeState>>(tolerance, tolerance), rhs, z,
      t0, t1, (t1 - t0) / 20.0);
  return Eigen::Map<const State>(z.data());
}

}  // namespace dlc
