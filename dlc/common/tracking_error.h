#pragma once

#include <Eigen/Dense>

namespace dlc {

/// The tracking error of one repetition, e(k) = y*(k) − y(k) for k = 1..p: element k − 1 pairs
/// with the input u(k − 1) that produced it (y(0) is the initial condition, not learned from).
/// Throws std::invalid_argument unless `desired` and `output` both have p + 1 >= 2 samples.
Eigen::VectorXd TrackingError(const Eigen::VectorXd& desired, const Eigen::VectorXd& output);

/// The two numbers a repetition is judged by.
struct ErrorNorms {
  double max_abs = 0.0;  ///< max_k |e(k)|
  double rms = 0.0;      ///< sqrt(mean_k e(k)²)
};

/// The norms of a TrackingError. One function for the learner that reports them and the
/// coordinator that checks the report, so that both give the same bits for the same samples.
/// Throws std::invalid_argument for an empty error.
ErrorNorms ErrorNormsOf(const Eigen::VectorXd& error);

}  // namespace dlc
