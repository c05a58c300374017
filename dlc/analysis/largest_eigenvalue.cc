#include "dlc/analysis/largest_eigenvalue.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace dlc {
namespace {

using Eigen::Index;

// Whether to solve the small projected problem after `columns` basis vectors: each time early
// on (small problems converge there), then every 16 steps, since each solve costs O(columns³).
bool CheckAfter(Index columns) { return columns <= 16 || columns % 16 == 0; }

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
  const Index capacity = std::min<Index>(size, options.basis_size);
  // basis: orthonormal V; projected: H = Vᵀ A V. The invariant A V = V H + w e_lastᵀ holds
  // throughout, also after a restart (then H's first `kept` rows and columns are the kept Ritz
  // values on the diagonal and their coupling to the next vector).
  Eigen::MatrixXd basis(size, capacity);
  Eigen::MatrixXd projected = Eigen::MatrixXd::Zero(capacity, capacity);
  for (Index i = 0; i < size; ++i) basis(i, 0) = uniform(engine);
  basis.col(0).normalize();
  Index columns = 0;  // of basis that are set and whose H column is known
  Index next = 1;     // basis.col(next - 1) is the vector to expand next
  int restarts = 0;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ritz;
  while (true) {
    const Index j = next - 1;
    Eigen::VectorXd w = times(basis.col(j));
    ++estimate.products;
    if (w.size() != size) {
      throw std::logic_error("Lanczos: operator returned " + std::to_string(w.size()) +
                             " entries for " + std::to_string(size));
    }
    // Full orthogonalization: plain three-term Lanczos loses orthogonality as soon as a Ritz
    // value converges, and ghost copies of it would follow. A second pass where the first
    // cancelled much of w (the DGKS test, "twice is enough").
    const auto previous = basis.leftCols(next);
    const double before = w.norm();
    Eigen::VectorXd coefficients = previous.transpose() * w;
    w.noalias() -= previous * coefficients;
    if (w.norm() < 0.7071 * before) {
      const Eigen::VectorXd correction = previous.transpose() * w;
      w.noalias() -= previous * correction;
      coefficients += correction;
    }
    projected.col(j).head(next) = coefficients;
    projected.row(j).head(next) = coefficients.transpose();
    columns = next;
    const double beta = w.norm();

    const bool full = columns == capacity;
    const double scale = projected.topLeftCorner(columns, columns).cwiseAbs().maxCoeff();
    const bool invariant = beta <= 1e-14 * scale || columns == size;
    if (!(invariant || full || CheckAfter(columns))) {
      basis.col(next++) = w / beta;
      continue;
    }
    ritz.compute(projected.topLeftCorner(columns, columns));
    // Eigenvalues ascending: the last is the largest Ritz value; its residual is β |s_last|.
    estimate.value = ritz.eigenvalues()(columns - 1);
    estimate.residual = invariant ? 0.0 : beta * std::abs(ritz.eigenvectors()(columns - 1, columns - 1));
    estimate.converged =
        invariant || estimate.residual <= options.relative_tolerance * std::abs(estimate.value);
    if (estimate.converged) break;
    if (!full) {
      basis.col(next++) = w / beta;
      continue;
    }
    if (restarts++ == options.max_restarts) break;
    // Thick restart: keep the top half of the Ritz vectors (A y_i = θ_i y_i + b_i v), continue
    // from the residual direction v = w / β with the couplings b_i = β s_last,i.
    const Index kept = std::max<Index>(1, capacity / 2);
    const Eigen::MatrixXd top = ritz.eigenvectors().rightCols(kept);
    basis.leftCols(kept) = basis * top;  // Eigen evaluates the product into a temporary first
    projected.setZero();
    projected.topLeftCorner(kept, kept).diagonal() = ritz.eigenvalues().tail(kept);
    projected.row(kept).head(kept) = beta * top.row(columns - 1);
    projected.col(kept).head(kept) = beta * top.row(columns - 1).transpose();
    basis.col(kept) = w / beta;
    next = kept + 1;
  }
  return estimate;
}

}  // namespace dlc
