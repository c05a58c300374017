#include "core/largest_eigenvalue.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace dlc {
namespace {

using Eigen::Index;

// The best Ritz pair of one Lanczos run: θ, its residual and its vector (in the full space).
struct RitzPair {
  double value = 0.0;
  double residual = 0.0;
  Eigen::VectorXd vector;
  bool exact = false;  // the Krylov space became invariant: θ is an eigenvalue
};

// Whether to solve the small tridiagonal problem after `columns` basis vectors: each time early
// on, then every few steps, since each solve costs O(columns³).
bool CheckAfter(Index columns) { return columns <= 32 || columns % 8 == 0; }

// One Lanczos run of at most `basis_size` steps from the unit vector `start`.
RitzPair LanczosRun(const LinearMap& times, const Eigen::VectorXd& start, Index basis_size,
                    double tolerance, int* products) {
  const Index size = start.size();
  Eigen::MatrixXd basis(size, basis_size);
  Eigen::VectorXd alpha(basis_size), beta(basis_size);
  basis.col(0) = start;
  RitzPair best;
  for (Index j = 0; j < basis_size; ++j) {
    Eigen::VectorXd w = times(basis.col(j));
    ++*products;
    if (w.size() != size) {
      throw std::logic_error("Lanczos: operator returned " + std::to_string(w.size()) +
                             " entries for " + std::to_string(size));
    }
    alpha(j) = basis.col(j).dot(w);
    // Full reorthogonalization, twice ("twice is enough"): the three-term recurrence alone loses
    // orthogonality as soon as a Ritz value converges, and ghost copies of it would follow.
    const auto previous = basis.leftCols(j + 1);
    for (int pass = 0; pass < 2; ++pass) w.noalias() -= previous * (previous.transpose() * w);
    beta(j) = w.norm();

    const Index columns = j + 1;
    const bool last = columns == basis_size;
    // The space is invariant (to rounding) when w vanishes against the operator's scale.
    const double scale = std::max(alpha.head(columns).cwiseAbs().maxCoeff(),
                                  columns > 1 ? beta.head(columns - 1).maxCoeff() : 0.0);
    const bool invariant = beta(j) <= 1e-14 * scale || columns == size;
    if (invariant || last || CheckAfter(columns)) {
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> tridiagonal;
      tridiagonal.computeFromTridiagonal(alpha.head(columns), beta.head(columns - 1),
                                         Eigen::ComputeEigenvectors);
      // Eigenvalues ascending: the last is the largest Ritz value.
      const Eigen::VectorXd top = tridiagonal.eigenvectors().col(columns - 1);
      best.value = tridiagonal.eigenvalues()(columns - 1);
      best.residual = invariant ? 0.0 : beta(j) * std::abs(top(columns - 1));
      best.exact = invariant;
      if (invariant || last || best.residual <= tolerance * std::abs(best.value)) {
        best.vector = basis.leftCols(columns) * top;
        return best;
      }
    }
    basis.col(j + 1) = w / beta(j);
  }
  return best;  // not reached: the last step returns
}

}  // namespace

EigenvalueEstimate LargestEigenvalue(const LinearMap& times, Index size,
                                     const LanczosOptions& options) {
  if (size < 0) throw std::invalid_argument("Lanczos: negative size");
  if (options.basis_size < 2) {
    throw std::invalid_argument("Lanczos: basis_size must be >= 2 (got " +
                                std::to_string(options.basis_size) + ")");
  }
  EigenvalueEstimate estimate;
  if (size == 0) {
    estimate.converged = true;
    return estimate;
  }
  std::mt19937 engine(options.seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXd start(size);
  for (Index i = 0; i < size; ++i) start(i) = uniform(engine);
  start.normalize();

  const Index basis_size = std::min<Index>(size, options.basis_size);
  for (int run = 0; run <= options.max_restarts; ++run) {
    const RitzPair ritz = LanczosRun(times, start, basis_size, options.relative_tolerance,
                                     &estimate.products);
    estimate.value = ritz.value;
    estimate.residual = ritz.residual;
    estimate.converged =
        ritz.exact || ritz.residual <= options.relative_tolerance * std::abs(ritz.value);
    if (estimate.converged) break;
    start = ritz.vector.normalized();
  }
  return estimate;
}

}  // namespace dlc
