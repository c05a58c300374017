#pragma once

// Random plants for the lifted-analysis tests: a second source of truth needs models that no
// formula was written for.

#include <random>

#include <Eigen/Dense>

#include "dlc/analysis/sampled_linear_model.h"

namespace dlc {
namespace test {

/// A time-varying model of p steps, n states and m axes with entries uniform in [−1, 1]
/// (A(k) scaled by `a_scale`, e.g. 0.6 to keep it from growing), reproducible from `seed`.
inline SampledLinearModel RandomTimeVaryingModel(int p, int n, int m, unsigned seed,
                                                 double a_scale = 1.0) {
  std::mt19937 engine(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const auto random = [&](int rows, int cols) {
    Eigen::MatrixXd M(rows, cols);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) M(r, c) = uniform(engine);
    return M;
  };
  SampledLinearModel model;
  for (int k = 0; k < p; ++k) {
    model.A.push_back(a_scale * random(n, n));
    model.B.push_back(random(n, m));
  }
  model.C = random(m, n);
  return model;
}

}  // namespace test
}  // namespace dlc
