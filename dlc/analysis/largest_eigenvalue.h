#pragma once

#include <cstdint>

#include <Eigen/Dense>

#include "dlc/analysis/lifted_operator.h"

namespace dlc {

/// How far LargestEigenvalue() iterates.
struct LanczosOptions {
  /// Stop once the Ritz residual is at most this times the Ritz value.
  double relative_tolerance = 1e-12;
  /// The largest Krylov basis (memory: size × this doubles) before a thick restart.
  int basis_size = 64;
  /// Restarts before giving up (the estimate then says converged = false).
  int max_restarts = 200;
  std::uint32_t seed = 1;  ///< of the random start vector: a run repeats bit for bit
};

/// The largest eigenvalue of a symmetric operator and how well it is known.
struct EigenvalueEstimate {
  double value = 0.0;     ///< the largest Ritz value θ
  double residual = 0.0;  ///< ‖A y − θ y‖ of its unit Ritz vector y: an eigenvalue is within it
  int products = 0;       ///< applications of the operator
  bool converged = false; ///< residual <= relative_tolerance · |θ|
};

/// The largest eigenvalue of the symmetric size×size operator `times` by Lanczos with full
/// reorthogonalization (the small projected eigenproblem by Eigen's SelfAdjointEigenSolver),
/// thick-restarted when the basis is full: the top half of the Ritz vectors is kept. The eigenvalue found is the largest unless the start vector
/// is orthogonal to its eigenvector (probability zero for the random start). Precondition:
/// `times` is symmetric; size >= 0 (0 gives value 0).
EigenvalueEstimate LargestEigenvalue(const LinearMap& times, Eigen::Index size,
                                     const LanczosOptions& options = {});

}  // namespace dlc
