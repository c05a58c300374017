#pragma once

#include <Eigen/Dense>

namespace dlc {

/// ρ(M) of a square matrix from the strongly connected components of its exact zero pattern
/// (an edge i → j where M(i, j) != 0): permuted into block triangular form by them, M's
/// eigenvalues are its diagonal blocks', each computed alone (a 1×1 block exactly).
///
/// Why: E = I − P L of a non-causal law is not block lower-triangular in time, but it often is
/// reducible, e.g. an axis with a causal law (its E_i triangular, one eigenvalue repeated p
/// times in a Jordan chain) or an axis no other axis drives. A general eigensolver on the whole
/// matrix would move such a p-fold eigenvalue by about ε^(1/p) (0.1 at p = 50); block by block
/// it is exact. What stays in one block (the non-causal axes' own coupled dynamics) is solved
/// densely and is as well conditioned as that block is. O(n²) for the pattern, plus the blocks'
/// O(Σ size³). Precondition: M square.
double ReducibleSpectralRadius(const Eigen::MatrixXd& matrix);

}  // namespace dlc
