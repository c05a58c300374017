#include "dlc/analysis/q_filtered_lifted.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "dlc/analysis/largest_eigenvalue.h"

namespace dlc {
namespace {

using Eigen::Index;

auto AxisEntries(Index steps, int num_axes, int axis) {
  return Eigen::seqN(axis, steps, num_axes);
}

}  // namespace

LiftedQFilter::LiftedQFilter(int steps, std::vector<std::optional<ZeroPhaseFilter>> axes)
    : steps_(steps), axes_(std::move(axes)) {
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    if (axes_[i] && steps_ < axes_[i]->min_length()) {
      throw std::invalid_argument("lifted Q-filter: axis " + std::to_string(i) +
                                  "'s filter needs p >= " +
                                  std::to_string(axes_[i]->min_length()) + ", p = " +
                                  std::to_string(steps_));
    }
  }
}

Eigen::VectorXd LiftedQFilter::Times(const Eigen::VectorXd& x) const {
  Eigen::VectorXd y = x;
  for (int i = 0; i < num_axes(); ++i) {
    if (!axes_[i]) continue;
    const auto entries = AxisEntries(steps_, num_axes(), i);
    y(entries) = axes_[i]->Apply(x(entries));
  }
  return y;
}

Eigen::VectorXd LiftedQFilter::TransposeTimes(const Eigen::VectorXd& x) const {
  Eigen::VectorXd y = x;
  for (int i = 0; i < num_axes(); ++i) {
    if (!axes_[i]) continue;
    const auto entries = AxisEntries(steps_, num_axes(), i);
    y(entries) = axes_[i]->ApplyTransposed(x(entries));
  }
  return y;
}

bool LiftedQFilter::any() const {
  return std::any_of(axes_.begin(), axes_.end(), [](const auto& q) { return q.has_value(); });
}

QFilteredInputOperator::QFilteredInputOperator(SampledLinearModel model,
                                               std::vector<AxisLearningOperator> learning,
                                               LiftedQFilter q)
    : error_(std::move(model), std::move(learning)), q_(std::move(q)) {
  if (q_.num_axes() != error_.num_axes() || q_.size() != error_.size()) {
    throw std::invalid_argument("Q-filtered operator: the Q-filter has " +
                                std::to_string(q_.num_axes()) + " axes and " +
                                std::to_string(q_.size()) + " entries, the model " +
                                std::to_string(error_.num_axes()) + " and " +
                                std::to_string(error_.size()));
  }
}

Eigen::VectorXd QFilteredInputOperator::PlantTimes(const Eigen::VectorXd& u) const {
  return LiftedPlantTimes(error_.model(), u);
}

Eigen::VectorXd QFilteredInputOperator::Times(const Eigen::VectorXd& x) const {
  return q_.Times(x - error_.LearningTimes(PlantTimes(x)));
}

Eigen::VectorXd QFilteredInputOperator::TransposeTimes(const Eigen::VectorXd& y) const {
  const Eigen::VectorXd z = q_.TransposeTimes(y);
  return z - LiftedPlantTransposeTimes(error_.model(), error_.LearningTransposeTimes(z));
}

Eigen::VectorXd QFilteredInputOperator::NextInput(const Eigen::VectorXd& u,
                                                  const Eigen::VectorXd& e) const {
  return q_.Times(u + error_.LearningTimes(e));
}

QFilteredAnalysis AnalyzeQFiltered(const QFilteredInputOperator& m,
                                   const MatrixFreeOptions& options) {
  QFilteredAnalysis result;
  LanczosOptions lanczos;
  lanczos.relative_tolerance = options.relative_tolerance;
  lanczos.basis_size = options.basis_size;
  lanczos.max_restarts = options.max_restarts;
  const EigenvalueEstimate gram = LargestEigenvalue(
      [&m](const Eigen::VectorXd& x) { return m.TransposeTimes(m.Times(x)); }, m.size(), lanczos);
  result.max_singular_value = std::sqrt(std::max(gram.value, 0.0));
  result.max_singular_value_bound = gram.value > 0.0 ? gram.residual / gram.value : 0.0;
  result.max_singular_value_settled = gram.converged;
  if (m.size() > kQFilteredSpectralRadiusSize) {
    // Q is not causal, so M is not block-triangular: its spectrum is not on its diagonal.
    result.spectral_radius = result.max_singular_value;
    result.spectral_radius_is_bound = true;
    return result;
  }
  Eigen::MatrixXd dense(m.size(), m.size());
  Eigen::VectorXd unit = Eigen::VectorXd::Zero(m.size());
  for (Index j = 0; j < m.size(); ++j) {
    unit(j) = 1.0;
    dense.col(j) = m.Times(unit);
    unit(j) = 0.0;
  }
  result.spectral_radius = Eigen::EigenSolver<Eigen::MatrixXd>(dense, false)
                               .eigenvalues()
                               .cwiseAbs()
                               .maxCoeff();
  return result;
}

std::vector<double> PredictedQFilteredErrorNorms(const QFilteredInputOperator& m,
                                                 const Eigen::VectorXd& first_input,
                                                 const Eigen::VectorXd& first_error,
                                                 int repetitions) {
  if (repetitions < 0) throw std::invalid_argument("predicted errors: repetitions < 0");
  std::vector<double> norms;
  norms.reserve(repetitions);
  // e^j = r − P u^j with r = e¹ + P u¹: the error a zero input would leave.
  const Eigen::VectorXd zero_input_error = first_error + m.PlantTimes(first_input);
  Eigen::VectorXd u = first_input, e = first_error;
  for (int j = 0; j < repetitions; ++j) {
    norms.push_back(e.norm());
    u = m.NextInput(u, e);
    e = zero_input_error - m.PlantTimes(u);
  }
  return norms;
}

}  // namespace dlc
