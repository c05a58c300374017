#include "plant_server/repetition_tape.h"

#include <algorithm>
#include <limits>

namespace dlc {

RepetitionTape::RepetitionTape(int num_axes, int steps)
    : num_axes_(num_axes),
      steps_(steps),
      u_(num_axes, Eigen::VectorXd::Zero(steps)),
      in_(num_axes, std::vector<char>(steps, 0)),
      row_count_(num_axes, 0),
      applied_(num_axes, Eigen::VectorXd::Zero(steps)),
      held_(num_axes, std::vector<int8_t>(steps, 0)),
      positions_(num_axes, Eigen::VectorXd::Zero(steps + 1)),
      velocities_(num_axes, Eigen::VectorXd::Zero(steps + 1)),
      digests_(num_axes),
      misses_(num_axes, 0) {}

void RepetitionTape::Clear() {
  for (int i = 0; i < num_axes_; ++i) {
    std::fill(in_[i].begin(), in_[i].end(), 0);
    std::fill(held_[i].begin(), held_[i].end(), 0);
    row_count_[i] = 0;
    misses_[i] = 0;
    digests_[i].Reset();
  }
}

bool RepetitionTape::HasSample(int k) const {
  for (int i = 0; i < num_axes_; ++i) {
    if (!Has(i, k)) return false;
  }
  return true;
}

bool RepetitionTape::IsFull() const {
  for (int i = 0; i < num_axes_; ++i) {
    if (!HasRow(i)) return false;
  }
  return true;
}

void RepetitionTape::Write(int axis, int k, double u) {
  u_[axis](k) = u;
  in_[axis][k] = 1;
  ++row_count_[axis];
}

void RepetitionTape::WriteRow(int axis, const Eigen::VectorXd& table) {
  u_[axis] = table;
  std::fill(in_[axis].begin(), in_[axis].end(), 1);
  row_count_[axis] = steps_;
}

int RepetitionTape::Apply(int k, Eigen::VectorXd* applied, const Actuator& actuator) {
  applied->resize(num_axes_);
  int missed = 0;
  for (int i = 0; i < num_axes_; ++i) {
    if (Has(i, k)) {
      (*applied)(i) = u_[i](k);
    } else {
      // Missed: the actuator keeps what it had, the previous sample's input.
      (*applied)(i) = applied_[i](k - 1);
      held_[i][k] = 1;
      ++misses_[i];
      ++missed;
    }
  }
  if (actuator) actuator(*applied);
  for (int i = 0; i < num_axes_; ++i) {
    applied_[i](k) = (*applied)(i);
    digests_[i].Add((*applied)(i));
  }
  return missed;
}

void RepetitionTape::Measured(int k, const std::vector<JointMeasurement>& measured,
                              bool has_velocity) {
  for (int i = 0; i < num_axes_; ++i) {
    positions_[i](k) = measured[i].position;
    velocities_[i](k) =
        has_velocity ? measured[i].velocity : std::numeric_limits<double>::quiet_NaN();
  }
}

axis_history_t RepetitionTape::History(int axis) const {
  axis_history_t history{};
  history.utime = 0;
  history.num_samples = steps_ + 1;
  const Eigen::VectorXd& y = positions_[axis];
  const Eigen::VectorXd& v = velocities_[axis];
  const Eigen::VectorXd& u = applied_[axis];
  history.position.assign(y.data(), y.data() + y.size());
  history.velocity.assign(v.data(), v.data() + v.size());
  history.num_inputs = steps_;
  history.input.assign(u.data(), u.data() + u.size());
  history.held = held_[axis];
  return history;
}

}  // namespace dlc
