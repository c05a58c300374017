#pragma once

#include <vector>

#include <Eigen/Dense>

namespace dlc {

/// A sampled (possibly time-varying) linear model of a plant over one repetition:
///   x(k+1) = A(k) x(k) + B(k) u(k),   y(k) = C x(k),   k = 0 .. steps-1.
/// For a nonlinear plant it is the linearization about the desired trajectory, so x is the
/// deviation from it. One output row and one input column per axis.
struct SampledLinearModel {
  std::vector<Eigen::MatrixXd> A;  ///< A(k), n×n, k = 0 .. steps-1.
  std::vector<Eigen::MatrixXd> B;  ///< B(k), n×m.
  Eigen::MatrixXd C;               ///< m×n; row i is axis i's learned output.
  /// The axis each state belongs to (n entries; -1 for a state of none, e.g. a joint no axis
  /// drives or an actuator's activation). Empty: the states are grouped per axis in equal
  /// consecutive blocks, as the built-in robot's [r, ṙ, θ, θ̇].
  std::vector<int> state_axis;

  int steps() const { return static_cast<int>(A.size()); }      ///< p: the size of A
  int num_axes() const { return static_cast<int>(C.rows()); }   ///< m: C's rows
  int num_states() const { return static_cast<int>(C.cols()); } ///< n: C's columns
};

}  // namespace dlc
