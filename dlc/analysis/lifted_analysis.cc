#include "dlc/analysis/lifted_analysis.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include "dlc/analysis/lifted_operator.h"
#include "dlc/analysis/reducible_spectral_radius.h"

namespace dlc {
namespace {

using Eigen::Index;

std::string Size(Index rows, Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

// The entries of a lifted matrix that belong to axis `axis`: rows and columns axis, axis+m, ...
auto AxisIndices(Index steps, int num_axes, int axis) {
  return Eigen::seqN(axis, steps, num_axes);
}

double SpectralRadiusOf(const Eigen::MatrixXd& matrix) {
  if (matrix.size() == 0) return 0.0;
  return matrix.eigenvalues().cwiseAbs().maxCoeff();
}

// Spectral radius of a matrix built from causal (block lower-triangular) factors. Its eigenvalues
// are exactly those of its diagonal blocks; a general eigensolver on the whole matrix would be
// useless here, since E typically has one eigenvalue repeated p times in a long Jordan chain,
// where rounding ε moves the computed eigenvalues by about ε^(1/p). A matrix that is not block
// lower-triangular (a non-causal law) goes by the components of its pattern, for that reason.
double BlockTriangularSpectralRadius(const Eigen::MatrixXd& matrix, Index block) {
  const Index size = matrix.rows();
  bool lower = true;
  for (Index start = 0; start + block < size && lower; start += block) {
    lower = matrix.block(start, start + block, block, size - start - block).isZero(0.0);
  }
  if (!lower) return ReducibleSpectralRadius(matrix);
  double radius = 0.0;
  for (Index start = 0; start < size; start += block) {
    radius = std::max(radius, SpectralRadiusOf(matrix.block(start, start, block, block)));
  }
  return radius;
}

double MaxSingularValue(const Eigen::MatrixXd& matrix) {
  if (matrix.size() == 0) return 0.0;
  return Eigen::BDCSVD<Eigen::MatrixXd>(matrix).singularValues()(0);
}

}  // namespace

Eigen::MatrixXd LiftedPlant(const SampledLinearModel& model) {
  ValidateSampledModel(model);
  const int p = model.steps();
  const Index m = model.num_axes();
  Eigen::MatrixXd lifted = Eigen::MatrixXd::Zero(p * m, p * m);
  for (int l = 0; l < p; ++l) {
    // response = Φ(k+1, l+1) B(l), advanced one A at a time: the state a pulse at step l leaves.
    Eigen::MatrixXd response = model.B[l];
    for (int k = l; k < p; ++k) {
      if (k > l) response = model.A[k] * response;
      lifted.block(k * m, l * m, m, m) = model.C * response;
    }
  }
  return lifted;
}

Eigen::MatrixXd DecoupledLiftedPlant(const Eigen::MatrixXd& lifted_plant, int num_axes,
                                     int axis) {
  if (num_axes <= 0 || axis < 0 || axis >= num_axes) {
    throw std::invalid_argument("decoupled lifted plant: axis " + std::to_string(axis) +
                                " outside 0.." + std::to_string(num_axes - 1));
  }
  if (lifted_plant.rows() != lifted_plant.cols() || lifted_plant.rows() % num_axes != 0) {
    throw std::invalid_argument("decoupled lifted plant: P is " +
                                Size(lifted_plant.rows(), lifted_plant.cols()) +
                                ", expected square with a multiple of " +
                                std::to_string(num_axes) + " rows");
  }
  const Index p = lifted_plant.rows() / num_axes;
  const auto indices = AxisIndices(p, num_axes, axis);
  return lifted_plant(indices, indices);
}

Eigen::MatrixXd LiftedLearning(const std::vector<Eigen::MatrixXd>& axis_learning) {
  if (axis_learning.empty()) throw std::invalid_argument("lifted learning: no axes");
  const Index p = axis_learning.front().rows();
  const int m = static_cast<int>(axis_learning.size());
  Eigen::MatrixXd lifted = Eigen::MatrixXd::Zero(p * m, p * m);
  for (int i = 0; i < m; ++i) {
    if (axis_learning[i].rows() != p || axis_learning[i].cols() != p) {
      throw std::invalid_argument("lifted learning: L_" + std::to_string(i) + " is " +
                                  Size(axis_learning[i].rows(), axis_learning[i].cols()) +
                                  ", expected " + Size(p, p));
    }
    const auto indices = AxisIndices(p, m, i);
    lifted(indices, indices) = axis_learning[i];
  }
  return lifted;
}

LiftedAnalysis AnalyzeLifted(const SampledLinearModel& model,
                             const std::vector<Eigen::MatrixXd>& axis_learning) {
  ValidateSampledModel(model);
  const int p = model.steps();
  const int m = model.num_axes();
  if (static_cast<int>(axis_learning.size()) != m) {
    throw std::invalid_argument("lifted analysis: " + std::to_string(axis_learning.size()) +
                                " learning matrices for " + std::to_string(m) + " axes");
  }
  for (int i = 0; i < m; ++i) {
    if (axis_learning[i].rows() != p || axis_learning[i].cols() != p) {
      throw std::invalid_argument("lifted analysis: L_" + std::to_string(i) + " is " +
                                  Size(axis_learning[i].rows(), axis_learning[i].cols()) +
                                  ", expected p x p with p = " + std::to_string(p));
    }
  }

  LiftedAnalysis result;
  result.P = LiftedPlant(model);
  result.L = LiftedLearning(axis_learning);
  result.E = Eigen::MatrixXd::Identity(p * m, p * m) - result.P * result.L;
  result.spectral_radius = BlockTriangularSpectralRadius(result.E, m);
  result.max_singular_value = MaxSingularValue(result.E);

  std::vector<Eigen::VectorXd> diagonals;
  for (int i = 0; i < m; ++i) {
    AxisAnalysis axis;
    axis.P = DecoupledLiftedPlant(result.P, m, i);
    axis.L = axis_learning[i];
    axis.E = Eigen::MatrixXd::Identity(p, p) - axis.P * axis.L;
    axis.gain = axis.L(0, 0);
    axis.spectral_radius = BlockTriangularSpectralRadius(axis.E, 1);
    axis.max_singular_value = MaxSingularValue(axis.E);
    diagonals.push_back(axis.L.diagonal());
    axis.condition = DecoupledCondition(model, i, diagonals.back());
    result.decoupled_condition_max =
        std::max(result.decoupled_condition_max, axis.condition.maxCoeff());
    result.axes.push_back(std::move(axis));
  }
  result.coupled_condition = CoupledCondition(model, diagonals);
  result.coupled_condition_max = result.coupled_condition.maxCoeff();
  return result;
}

Eigen::VectorXd DecoupledCondition(const SampledLinearModel& model, int axis,
                                   const Eigen::VectorXd& learning_diagonal) {
  ValidateSampledModel(model);
  const int p = model.steps();
  if (axis < 0 || axis >= model.num_axes() || learning_diagonal.size() != p) {
    throw std::invalid_argument("decoupled condition: axis " + std::to_string(axis) + " of " +
                                std::to_string(model.num_axes()) + " with a diagonal of " +
                                std::to_string(learning_diagonal.size()) + " entries, p = " +
                                std::to_string(p));
  }
  Eigen::VectorXd condition(p);
  for (int k = 0; k < p; ++k) {
    // (C B(k))_ii, the diagonal of the decoupled P_i.
    const double influence = model.C.row(axis).dot(model.B[k].col(axis));
    condition(k) = std::abs(1.0 - influence * learning_diagonal(k));
  }
  return condition;
}

Eigen::VectorXd CoupledCondition(const SampledLinearModel& model,
                                 const std::vector<Eigen::VectorXd>& learning_diagonals) {
  ValidateSampledModel(model);
  const int p = model.steps(), m = model.num_axes();
  if (static_cast<int>(learning_diagonals.size()) != m) {
    throw std::invalid_argument("coupled condition: " + std::to_string(learning_diagonals.size()) +
                                " diagonals for " + std::to_string(m) + " axes");
  }
  for (int i = 0; i < m; ++i) {
    if (learning_diagonals[i].size() != p) {
      throw std::invalid_argument("coupled condition: L_" + std::to_string(i) + "'s diagonal has " +
                                  std::to_string(learning_diagonals[i].size()) +
                                  " entries, expected p = " + std::to_string(p));
    }
  }
  Eigen::VectorXd condition(p);
  Eigen::VectorXd gains(m);
  for (int k = 0; k < p; ++k) {
    for (int i = 0; i < m; ++i) gains(i) = learning_diagonals[i](k);
    const Eigen::MatrixXd step_matrix =
        Eigen::MatrixXd::Identity(m, m) - model.C * model.B[k] * gains.asDiagonal();
    condition(k) = SpectralRadiusOf(step_matrix);
  }
  return condition;
}

Eigen::MatrixXd CouplingRatios(const SampledLinearModel& model) {
  ValidateSampledModel(model);
  const int p = model.steps();
  const Index n = model.num_states(), m = model.num_axes();
  Eigen::MatrixXd ratios(p, n * m);
  for (int k = 0; k < p; ++k) {
    const Eigen::MatrixXd magnitude = model.B[k].cwiseAbs();
    for (Index i = 0; i < m; ++i) {
      const double main = magnitude.col(i).maxCoeff();
      for (Index j = 0; j < n; ++j) {
        // An input that reaches no state at this step has no coupling to report.
        ratios(k, j * m + i) = main > 0.0 ? magnitude(j, i) / main : 0.0;
      }
    }
  }
  return ratios;
}

Eigen::MatrixXcd StepEigenvalues(const SampledLinearModel& model) {
  ValidateSampledModel(model);
  const int p = model.steps();
  const Index n = model.num_states();
  Eigen::MatrixXcd eigenvalues(p, n);
  for (int k = 0; k < p; ++k) {
    Eigen::VectorXcd values = model.A[k].eigenvalues();
    // A fixed order (largest magnitude first, then by real and imaginary part) so that columns
    // follow the same eigenvalue from step to step where possible.
    std::sort(values.data(), values.data() + n,
              [](const std::complex<double>& a, const std::complex<double>& b) {
                if (std::abs(a) != std::abs(b)) return std::abs(a) > std::abs(b);
                if (a.real() != b.real()) return a.real() > b.real();
                return a.imag() > b.imag();
              });
    eigenvalues.row(k) = values.transpose();
  }
  return eigenvalues;
}

}  // namespace dlc
