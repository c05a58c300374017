#pragma once

// Reproducible random vectors for the tests that check a product against its matrix.

#include <random>

#include <Eigen/Dense>

namespace dlc {
namespace test {

/// A vector of `size` entries uniform in [−1, 1], the same for the same `seed`.
inline Eigen::VectorXd RandomUniformVector(Eigen::Index size, unsigned seed) {
  std::mt19937 engine(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXd v(size);
  for (Eigen::Index k = 0; k < size; ++k) v(k) = uniform(engine);
  return v;
}

}  // namespace test
}  // namespace dlc
