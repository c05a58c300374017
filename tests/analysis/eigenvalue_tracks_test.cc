// The analysis's eigenvalue lines (dlc analyze, step_eigenvalues): each follows one eigenvalue
// by continuity, where sorting each step swaps them.
#include "dlc/analysis/eigenvalue_tracks.h"

#include <algorithm>
#include <complex>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace dlc {
namespace {

using Complex = std::complex<double>;

TEST(EigenvalueTracksTest, MinimalAssignmentIsTheCheapestPermutation) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0.0, 10.0);
  for (int n = 1; n <= 6; ++n) {
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::MatrixXd cost(n, n);
      for (Eigen::Index i = 0; i < cost.size(); ++i) cost(i) = unit(random);
      // The truth by enumerating every permutation.
      std::vector<int> permutation(n);
      std::iota(permutation.begin(), permutation.end(), 0);
      double best = std::numeric_limits<double>::infinity();
      do {
        double total = 0.0;
        for (int r = 0; r < n; ++r) total += cost(r, permutation[r]);
        best = std::min(best, total);
      } while (std::next_permutation(permutation.begin(), permutation.end()));
      const Eigen::VectorXi assigned = MinimalAssignment(cost);
      std::vector<int> columns(assigned.data(), assigned.data() + n);
      std::sort(columns.begin(), columns.end());
      for (int c = 0; c < n; ++c) ASSERT_EQ(columns[c], c) << "not a permutation";
      double total = 0.0;
      for (int r = 0; r < n; ++r) total += cost(r, assigned(r));
      EXPECT_NEAR(total, best, 1e-9) << "n = " << n << ", trial " << trial;
    }
  }
  EXPECT_THROW(MinimalAssignment(Eigen::MatrixXd(2, 3)), std::invalid_argument);
}

// Two real eigenvalues crossing at k = 10 (-1 + 0.1 k and 1 - 0.1 k) and a complex pair whose
// real part passes both: sorted by real part each step, the lines swap; followed, each line is
// one straight eigenvalue.
TEST(EigenvalueTracksTest, LinesFollowEachEigenvalueWhereTheSortedOrderSwaps) {
  const int steps = 21;
  auto truth = [](int k, int which) -> Complex {
    switch (which) {
      case 0: return {-1.0 + 0.1 * k, 0.0};
      case 1: return {1.0 - 0.1 * k, 0.0};
      case 2: return {0.9 - 0.09 * k, 0.3};
      default: return {0.9 - 0.09 * k, -0.3};
    }
  };
  Eigen::MatrixXcd per_step(steps, 4);
  std::mt19937 random(3);
  for (int k = 0; k < steps; ++k) {
    std::vector<int> order = {0, 1, 2, 3};
    std::shuffle(order.begin(), order.end(), random);  // as an eigensolver may give them
    for (int c = 0; c < 4; ++c) per_step(k, c) = truth(k, order[c]);
  }
  // Sorting per step does swap them (the bug this replaces).
  auto sorted_row = [&](int k) {
    std::vector<Complex> row;
    for (int c = 0; c < 4; ++c) row.push_back(per_step(k, c));
    std::sort(row.begin(), row.end(), [](Complex a, Complex b) {
      return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
    });
    return row;
  };
  EXPECT_EQ(sorted_row(0)[0], truth(0, 0));
  EXPECT_NE(sorted_row(20)[0], truth(20, 0)) << "sorted, the first line jumps to another eigenvalue";

  const Eigen::MatrixXcd followed = FollowEigenvalues(per_step);
  ASSERT_EQ(followed.rows(), steps);
  ASSERT_EQ(followed.cols(), 4);
  // Step 0 in sorted order: -1, 0.9 - 0.3i, 0.9 + 0.3i, 1; then each column stays its own.
  const std::vector<int> which_column = {0, 3, 2, 1};
  for (int k = 0; k < steps; ++k) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_NEAR(std::abs(followed(k, c) - truth(k, which_column[c])), 0.0, 1e-12)
          << "k " << k << " column " << c;
    }
  }
}

TEST(EigenvalueTracksTest, NonFiniteValuesDoNotPullTheOthers) {
  Eigen::MatrixXcd per_step(3, 2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  per_step << Complex(0.1, 0), Complex(0.9, 0),  //
      Complex(0.88, 0), Complex(nan, 0),          //
      Complex(0.12, 0), Complex(0.87, 0);
  const Eigen::MatrixXcd followed = FollowEigenvalues(per_step);
  EXPECT_EQ(followed(1, 1), Complex(0.88, 0)) << "0.9 goes on to 0.88";
  EXPECT_TRUE(std::isnan(followed(1, 0).real()));
  EXPECT_EQ(followed(2, 1), Complex(0.87, 0));
  EXPECT_EQ(FollowEigenvalues(Eigen::MatrixXcd(0, 3)).rows(), 0);
}

}  // namespace
}  // namespace dlc
