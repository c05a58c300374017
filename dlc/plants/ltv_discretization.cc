#include "dlc/plants/ltv_discretization.h"

#include <vector>

#include <boost/numeric/odeint.hpp>

namespace dlc {

AffineLinearMap DiscretizeZeroOrderHold(const ContinuousLtvSystem& system, double t0, double t1,
                                        double tolerance) {
  namespace odeint = boost::numeric::odeint;
  const AffineLinearMap first = system(t0);
  const int n = static_cast<int>(first.A.rows());
  const int m = static_cast<int>(first.B.cols());
  const int cols = n + m + 1;  // Z = [Φ Γ ω], integrated as one n×(n+m+1) matrix ODE.

  using State = std::vector<double>;
  State z(static_cast<size_t>(n) * cols, 0.0);
  Eigen::Map<Eigen::MatrixXd>(z.data(), n, cols).leftCols(n).setIdentity();

  auto rhs = [&](const State& z_in, State& dz_out, double t) {
    const AffineLinearMap c = system(t);
    Eigen::Map<const Eigen::MatrixXd> Z(z_in.data(), n, cols);
    Eigen::Map<Eigen::MatrixXd> dZ(dz_out.data(), n, cols);
    dZ.noalias() = c.A * Z;
    dZ.middleCols(n, m) += c.B;
    dZ.col(n + m) += c.w;
  };
  odeint::integrate_adaptive(
      odeint::make_controlled<odeint::runge_kutta_dopri5<State>>(tolerance, tolerance), rhs, z, t0,
      t1, (t1 - t0) / 20.0);

  Eigen::Map<const Eigen::MatrixXd> Z(z.data(), n, cols);
  return {Z.leftCols(n), Z.middleCols(n, m), Z.col(n + m)};
}

}  // namespace dlc
