#include "dlc/analysis/lifted_operator.h"

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

namespace dlc {
namespace {

using Eigen::Index;

std::string Size(Index rows, Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

void RequireLiftedSize(const SampledLinearModel& model, const Eigen::VectorXd& x,
                       const char* what) {
  const Index expected = static_cast<Index>(model.steps()) * model.num_axes();
  if (x.size() != expected) {
    throw std::invalid_argument(std::string(what) + ": vector has " + std::to_string(x.size()) +
                                " entries, expected p·m = " + std::to_string(expected));
  }
}

// The entries of a lifted vector that belong to axis `axis`: axis, axis + m, ...
auto AxisEntries(Index steps, int num_axes, int axis) {
  return Eigen::seqN(axis, steps, num_axes);
}

}  // namespace

AxisLearningOperator DenseLearningOperator(Eigen::MatrixXd learning) {
  if (learning.rows() != learning.cols()) {
    throw std::invalid_argument("dense learning operator: L is " +
                                Size(learning.rows(), learning.cols()) + ", expected square");
  }
  AxisLearningOperator op;
  op.diagonal = learning.diagonal();
  // Shared, not copied, by the two products.
  const auto stored = std::make_shared<const Eigen::MatrixXd>(std::move(learning));
  op.times = [stored](const Eigen::VectorXd& x) -> Eigen::VectorXd { return *stored * x; };
  op.transpose_times = [stored](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return stored->transpose() * x;
  };
  return op;
}

void ValidateSampledModel(const SampledLinearModel& model) {
  const Index n = model.num_states(), m = model.num_axes();
  if (model.steps() == 0) throw std::invalid_argument("sampled model: no steps (A is empty)");
  if (model.B.size() != model.A.size()) {
    throw std::invalid_argument("sampled model: " + std::to_string(model.A.size()) +
                                " A matrices but " + std::to_string(model.B.size()) + " B");
  }
  if (n == 0 || m == 0) throw std::invalid_argument("sampled model: C is empty");
  for (int k = 0; k < model.steps(); ++k) {
    if (model.A[k].rows() != n || model.A[k].cols() != n) {
      throw std::invalid_argument("sampled model: A(" + std::to_string(k) + ") is " +
                                  Size(model.A[k].rows(), model.A[k].cols()) + ", expected " +
                                  Size(n, n));
    }
    if (model.B[k].rows() != n || model.B[k].cols() != m) {
      throw std::invalid_argument("sampled model: B(" + std::to_string(k) + ") is " +
                                  Size(model.B[k].rows(), model.B[k].cols()) + ", expected " +
                                  Size(n, m));
    }
  }
  if (!model.state_axis.empty()) {
    if (static_cast<Index>(model.state_axis.size()) != n) {
      throw std::invalid_argument("sampled model: state_axis has " +
                                  std::to_string(model.state_axis.size()) + " entries, expected " +
                                  std::to_string(n));
    }
    for (int axis : model.state_axis) {
      if (axis < -1 || axis >= m) {
        throw std::invalid_argument("sampled model: state_axis names axis " +
                                    std::to_string(axis) + ", expected -1 .. " +
                                    std::to_string(m - 1));
      }
    }
  }
}

Eigen::VectorXd LiftedPlantTimes(const SampledLinearModel& model, const Eigen::VectorXd& u) {
  ValidateSampledModel(model);
  RequireLiftedSize(model, u, "lifted plant product");
  const int p = model.steps(), m = model.num_axes();
  // Two state buffers swapped each step: no allocation inside the loop.
  Eigen::VectorXd state = Eigen::VectorXd::Zero(model.num_states()), next(model.num_states());
  Eigen::VectorXd y(u.size());
  for (int k = 0; k < p; ++k) {
    next.noalias() = model.A[k] * state;
    next.noalias() += model.B[k] * u.segment(k * m, m);
    state.swap(next);
    y.segment(k * m, m).noalias() = model.C * state;
  }
  return y;
}

Eigen::VectorXd LiftedPlantTransposeTimes(const SampledLinearModel& model,
                                          const Eigen::VectorXd& y) {
  ValidateSampledModel(model);
  RequireLiftedSize(model, y, "lifted plant transpose product");
  const int p = model.steps(), m = model.num_axes();
  // costate(l) = Σ_{k>=l} Φ(k+1, l+1)ᵀ Cᵀ y(k), so that (Pᵀ y)(l) = B(l)ᵀ costate(l).
  Eigen::VectorXd costate = Eigen::VectorXd::Zero(model.num_states()), next(model.num_states());
  Eigen::VectorXd product(y.size());
  for (int l = p - 1; l >= 0; --l) {
    if (l < p - 1) {
      next.noalias() = model.A[l + 1].transpose() * costate;
      costate.swap(next);
    }
    costate.noalias() += model.C.transpose() * y.segment(l * m, m);
    product.segment(l * m, m).noalias() = model.B[l].transpose() * costate;
  }
  return product;
}

SampledLinearModel DecoupledModel(const SampledLinearModel& model, int axis) {
  ValidateSampledModel(model);
  if (axis < 0 || axis >= model.num_axes()) {
    throw std::invalid_argument("decoupled model: axis " + std::to_string(axis) + " outside 0.." +
                                std::to_string(model.num_axes() - 1));
  }
  SampledLinearModel alone;
  alone.A = model.A;
  alone.B.reserve(model.B.size());
  for (const Eigen::MatrixXd& B : model.B) alone.B.push_back(B.col(axis));
  alone.C = model.C.row(axis);
  return alone;
}

LiftedErrorOperator::LiftedErrorOperator(SampledLinearModel model,
                                         std::vector<AxisLearningOperator> learning)
    : model_(std::move(model)), learning_(std::move(learning)) {
  ValidateSampledModel(model_);
  const int p = model_.steps(), m = model_.num_axes();
  if (static_cast<int>(learning_.size()) != m) {
    throw std::invalid_argument("lifted error operator: " + std::to_string(learning_.size()) +
                                " learning operators for " + std::to_string(m) + " axes");
  }
  for (int i = 0; i < m; ++i) {
    const AxisLearningOperator& op = learning_[i];
    if (!op.times || !op.transpose_times || op.diagonal.size() != p) {
      throw std::invalid_argument("lifted error operator: L_" + std::to_string(i) +
                                  " needs both products and a diagonal of p = " +
                                  std::to_string(p) + " entries (has " +
                                  std::to_string(op.diagonal.size()) + ")");
    }
  }
}

void LiftedErrorOperator::RequireSize(const Eigen::VectorXd& x, const char* what) const {
  RequireLiftedSize(model_, x, what);
}

Eigen::VectorXd LiftedErrorOperator::LearningTimes(const Eigen::VectorXd& x) const {
  RequireSize(x, "lifted learning product");
  const int p = model_.steps(), m = num_axes();
  Eigen::VectorXd product(x.size());
  for (int i = 0; i < m; ++i) {
    const auto entries = AxisEntries(p, m, i);
    product(entries) = learning_[i].times(x(entries));
  }
  return product;
}

Eigen::VectorXd LiftedErrorOperator::LearningTransposeTimes(const Eigen::VectorXd& x) const {
  RequireSize(x, "lifted learning transpose product");
  const int p = model_.steps(), m = num_axes();
  Eigen::VectorXd product(x.size());
  for (int i = 0; i < m; ++i) {
    const auto entries = AxisEntries(p, m, i);
    product(entries) = learning_[i].transpose_times(x(entries));
  }
  return product;
}

Eigen::VectorXd LiftedErrorOperator::Times(const Eigen::VectorXd& e) const {
  return e - LiftedPlantTimes(model_, LearningTimes(e));
}

Eigen::VectorXd LiftedErrorOperator::TransposeTimes(const Eigen::VectorXd& e) const {
  return e - LearningTransposeTimes(LiftedPlantTransposeTimes(model_, e));
}

}  // namespace dlc
