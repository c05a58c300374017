#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include <Eigen/Dense>

namespace dlc {

/// What one axis did in one repetition: the learner produces it, the coordinator collects it,
/// the run record writes it. A plain value, so that none of them needs the others' code.
struct AxisRepetitionReport {
  int rep = 0;   ///< 1-based
  int axis = 0;  ///< 0-based
  double max_abs_error = 0.0;  ///< max_k |e(k)|, k = 1..p
  double rms_error = 0.0;      ///< sqrt(mean_k e(k)²), k = 1..p
  Eigen::VectorXd desired;     ///< y*(k), k = 0..p
  Eigen::VectorXd output;      ///< y(k), k = 0..p
  Eigen::VectorXd input;       ///< u(k), k = 0..p-1, as applied
  /// held[k] = 1 where the plant held the previous input because u(k) missed its deadline
  /// (protocol.mode realtime); empty when nothing can be held (every other mode, a study).
  std::vector<std::int8_t> held;

  /// Inputs that missed their deadline: the held samples.
  int misses() const { return static_cast<int>(std::count(held.begin(), held.end(), 1)); }
};

}  // namespace dlc
