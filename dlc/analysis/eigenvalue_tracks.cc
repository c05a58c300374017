#include "dlc/analysis/eigenvalue_tracks.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace dlc {

Eigen::VectorXi MinimalAssignment(const Eigen::MatrixXd& cost) {
  if (cost.rows() != cost.cols()) {
    throw std::invalid_argument("MinimalAssignment: the cost matrix is not square");
  }
  // The Hungarian method with row and column potentials u, v (1-based, column 0 a sentinel):
  // rows enter one at a time, each along the shortest augmenting path of reduced costs.
  const int n = static_cast<int>(cost.rows());
  const double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(n + 1, 0.0);
  std::vector<int> row_of(n + 1, 0), way(n + 1, 0);  // row_of[column]: its row, 0 for none
  for (int row = 1; row <= n; ++row) {
    row_of[0] = row;
    int column = 0;
    std::vector<double> least(n + 1, kInf);
    std::vector<bool> used(n + 1, false);
    do {
      used[column] = true;
      const int r = row_of[column];
      double delta = kInf;
      int next = 0;
      for (int c = 1; c <= n; ++c) {
        if (used[c]) continue;
        const double reduced = cost(r - 1, c - 1) - u[r] - v[c];
        if (reduced < least[c]) {
          least[c] = reduced;
          way[c] = column;
        }
        if (least[c] < delta) {
          delta = least[c];
          next = c;
        }
      }
      for (int c = 0; c <= n; ++c) {
        if (used[c]) {
          u[row_of[c]] += delta;
          v[c] -= delta;
        } else {
          least[c] -= delta;
        }
      }
      column = next;
    } while (row_of[column] != 0);
    do {  // flip the path
      const int previous = way[column];
      row_of[column] = row_of[previous];
      column = previous;
    } while (column != 0);
  }
  Eigen::VectorXi assigned(n);
  for (int c = 1; c <= n; ++c) assigned(row_of[c] - 1) = c - 1;
  return assigned;
}

Eigen::MatrixXcd FollowEigenvalues(const Eigen::MatrixXcd& per_step) {
  const Eigen::Index steps = per_step.rows(), n = per_step.cols();
  Eigen::MatrixXcd followed(steps, n);
  if (steps == 0) return followed;
  std::vector<std::complex<double>> first;
  first.reserve(n);
  for (Eigen::Index c = 0; c < n; ++c) first.push_back(per_step(0, c));
  std::sort(first.begin(), first.end(), [](const auto& a, const auto& b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  for (Eigen::Index c = 0; c < n; ++c) followed(0, c) = first[c];
  for (Eigen::Index k = 1; k < steps; ++k) {
    // Where each track goes next: on along its last step (two lines crossing cross, rather
    // than bounce off each other), or where it is when it has no last step.
    Eigen::VectorXcd predicted = followed.row(k - 1).transpose();
    if (k >= 2) {
      for (Eigen::Index t = 0; t < n; ++t) {
        const std::complex<double> ahead = 2.0 * followed(k - 1, t) - followed(k - 2, t);
        if (std::isfinite(ahead.real()) && std::isfinite(ahead.imag())) predicted(t) = ahead;
      }
    }
    // cost(track, candidate): how far the candidate is from where the track goes.
    Eigen::MatrixXd cost(n, n);
    double finite_max = 0.0;
    for (Eigen::Index t = 0; t < n; ++t) {
      for (Eigen::Index c = 0; c < n; ++c) {
        cost(t, c) = std::abs(per_step(k, c) - predicted(t));
        if (std::isfinite(cost(t, c))) finite_max = std::max(finite_max, cost(t, c));
      }
    }
    // The method needs finite costs: a NaN or an infinity costs more than any finite move.
    const double unmatched = 2.0 * finite_max + 1.0;
    for (Eigen::Index i = 0; i < cost.size(); ++i) {
      if (!std::isfinite(cost(i))) cost(i) = unmatched;
    }
    const Eigen::VectorXi assigned = MinimalAssignment(cost);
    for (Eigen::Index t = 0; t < n; ++t) followed(k, t) = per_step(k, assigned(t));
  }
  return followed;
}

}  // namespace dlc
