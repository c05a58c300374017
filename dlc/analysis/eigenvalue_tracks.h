#pragma once

#include <Eigen/Dense>

namespace dlc {

/// The eigenvalues of a sequence of matrices (row k: those of A(k), in any order) rearranged
/// so that each column follows one eigenvalue by continuity: row 0 ordered by real part, then
/// imaginary part; each later row permuted to the assignment to the columns of least total
/// distance |λ_k - λ̂_k|, where λ̂_k = 2 λ_{k-1} - λ_{k-2} goes on along the column's last step
/// (λ_{k-1} at k = 1), so that lines that cross, cross (Hungarian method, O(n³) per step).
/// Sorting each row instead swaps two lines wherever their order changes.
/// A non-finite entry costs as much as any finite move, so it does not pull the others.
Eigen::MatrixXcd FollowEigenvalues(const Eigen::MatrixXcd& per_step);

/// The permutation `assigned` (assigned[r] = the column of `cost` given to row r) of least
/// total cost(r, assigned[r]) for a square matrix of finite costs. Precondition
/// (std::invalid_argument): square.
Eigen::VectorXi MinimalAssignment(const Eigen::MatrixXd& cost);

}  // namespace dlc
