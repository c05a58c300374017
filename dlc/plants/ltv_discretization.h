#pragma once

#include <functional>

#include <Eigen/Dense>

namespace dlc {

/// The affine map x ↦ A x + B u + w. For a continuous system it gives ẋ(t); for a sampled
/// one, x(k+1).
struct AffineLinearMap {
  Eigen::MatrixXd A;  ///< n×n
  Eigen::MatrixXd B;  ///< n×m
  Eigen::VectorXd w;  ///< n
};

/// A continuous linear time-varying system ẋ = A(t) x + B(t) u + w(t), given by its
/// coefficients at each time.
using ContinuousLtvSystem = std::function<AffineLinearMap(double t)>;

/// The exact sampled model of `system` over [t0, t1] with u held constant (zero-order hold):
///   A = Φ(t1, t0),  B = ∫ Φ(t1, τ) B(τ) dτ,  w = ∫ Φ(t1, τ) w(τ) dτ,
/// found by integrating Φ̇ = A(t) Φ, Γ̇ = A(t) Γ + B(t), ω̇ = A(t) ω + w(t) from
/// Φ = I, Γ = 0, ω = 0 at t0 with an adaptive Dormand–Prince integrator whose absolute and
/// relative tolerances are `tolerance`. Preconditions: t1 > t0, tolerance > 0, and the
/// coefficient shapes do not change with t.
AffineLinearMap DiscretizeZeroOrderHold(const ContinuousLtvSystem& system, double t0, double t1,
                                        double tolerance);

}  // namespace dlc
