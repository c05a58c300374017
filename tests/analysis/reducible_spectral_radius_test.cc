// ReducibleSpectralRadius against the dense eigensolver where that is exact enough, and where it
// is not (a long Jordan chain beside a dense block), against the known spectrum.
#include "dlc/analysis/reducible_spectral_radius.h"

#include <random>

#include <gtest/gtest.h>

namespace dlc {
namespace {

Eigen::MatrixXd RandomMatrix(int n, unsigned seed) {
  std::mt19937 engine(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = uniform(engine);
  return m;
}

TEST(ReducibleSpectralRadius, IsTheDenseOneOfAnIrreducibleMatrix) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const Eigen::MatrixXd m = RandomMatrix(30, seed);
    EXPECT_NEAR(ReducibleSpectralRadius(m), m.eigenvalues().cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(ReducibleSpectralRadius, KeepsAJordanChainExactBesideADenseBlock) {
  // Block upper-triangular (after a shuffle): a 60-long Jordan chain of 0.62 (what a causal
  // law's E_i is) driven by a dense symmetric block with eigenvalues in [0.1, 0.5].
  const int chain = 60, dense = 20, n = chain + dense;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < chain; ++k) {
    m(k, k) = 0.62;
    if (k > 0) m(k, k - 1) = 0.9;
  }
  const Eigen::MatrixXd q = RandomMatrix(dense, 7).householderQr().householderQ();
  const Eigen::VectorXd spectrum = Eigen::VectorXd::LinSpaced(dense, 0.1, 0.5);
  m.bottomRightCorner(dense, dense) = q * spectrum.asDiagonal() * q.transpose();
  m.topRightCorner(chain, dense) = 5.0 * RandomMatrix(dense, 8).topRows(1).replicate(chain, 1);
  // Interleave the two parts, as the lifted order interleaves axes.
  Eigen::VectorXi perm(n);
  for (int i = 0; i < n; ++i) perm(i) = (i * 37) % n;  // 37 is prime to 80
  const Eigen::PermutationMatrix<Eigen::Dynamic> shuffle(perm);
  const Eigen::MatrixXd shuffled = shuffle * m * shuffle.transpose();

  EXPECT_NEAR(ReducibleSpectralRadius(shuffled), 0.62, 1e-15);
  // The general eigensolver on the whole matrix moves the chain's eigenvalue (7e-9 here,
  // measured; Example 1's coupled pd + norm_optimal E by 0.1): the bound above tells them apart.
  EXPECT_GT(std::abs(shuffled.eigenvalues().cwiseAbs().maxCoeff() - 0.62), 1e-12);
}

TEST(ReducibleSpectralRadius, RefusesANonSquareMatrix) {
  EXPECT_THROW(ReducibleSpectralRadius(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
  EXPECT_EQ(ReducibleSpectralRadius(Eigen::MatrixXd::Zero(0, 0)), 0.0);
}

}  // namespace
}  // namespace dlc
