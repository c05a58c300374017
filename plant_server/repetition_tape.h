#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Dense>

#include "dlc/axis_history_t.hpp"
#include "dlc/common/input_digest.h"
#include "dlc/common/output_kind.h"

namespace dlc {

/// The plant's repetition tape: one repetition's inputs u_i(k) by axis and sample as they come
/// in, and what the plant did with them. Every mode writes it its own way: lock-step sample by
/// sample as every axis answers step k (the plant steps once the sample is complete), realtime
/// sample by sample as the inputs arrive before step k's deadline, batch a whole row per axis
/// (its table, before the play). Playing a sample (Apply) is the same in every mode: an axis's
/// input when it is on the tape, else the axis's previous input held (a miss: only realtime
/// misses). The tape keeps what was applied and held, the digest of the applied inputs
/// (plant_status_t.applied_digest) and the measured y(0..p), which the histories carry.
class RepetitionTape {
 public:
  /// A tape of `steps` samples (p >= 1) for `num_axes` axes.
  RepetitionTape(int num_axes, int steps);

  /// Empties the tape for a repetition started again: no input, nothing applied, no misses.
  void Clear();

  /// True when axis `axis` has its input for sample `k` (0 <= k < p).
  bool Has(int axis, int k) const { return in_[axis][k] != 0; }
  /// True when every axis has its input for sample `k`.
  bool HasSample(int k) const;
  /// True when axis `axis` has every sample (its table).
  bool HasRow(int axis) const { return row_count_[axis] == steps_; }
  /// True when every axis has every sample.
  bool IsFull() const;
  /// Axis `axis`'s inputs (only the samples it Has are set).
  const Eigen::VectorXd& Row(int axis) const { return u_[axis]; }

  /// Puts `u` as axis `axis`'s input for sample `k`. Precondition: !Has(axis, k).
  void Write(int axis, int k, double u);
  /// Puts a whole table (p samples) as axis `axis`'s inputs. Precondition: nothing of the axis
  /// on the tape yet.
  void WriteRow(int axis, const Eigen::VectorXd& table);

  /// What the plant's actuators make of the inputs of one sample (all axes), in place: the
  /// plant's saturation (Plant::Saturate).
  using Actuator = std::function<void(Eigen::VectorXd&)>;

  /// The inputs applied at sample `k`: each axis's own, or (missed) its applied input of sample
  /// k - 1 held, which counts as a miss of the axis, then as `actuator` applies them (none:
  /// as they are). Records them (applied, held, digest). Returns how many axes missed.
  /// Preconditions: samples 0..k-1 applied, and sample 0 complete (HasSample(0): nothing to
  /// hold before it).
  int Apply(int k, Eigen::VectorXd* applied, const Actuator& actuator = {});

  /// Records y(k) as `measured` (the plant's Measure() at sample k, 0 <= k <= p); the velocity
  /// is NaN when the plant has none.
  void Measured(int k, const std::vector<JointMeasurement>& measured, bool has_velocity);

  /// Axis `axis`'s history of the repetition (samples, applied inputs, held flags); the caller
  /// sets session, rep and nonce. Precondition: every sample applied and measured.
  axis_history_t History(int axis) const;

  /// Misses by axis since Clear().
  const std::vector<int>& misses() const { return misses_; }
  /// The digest of axis `axis`'s inputs as applied since Clear().
  std::uint64_t digest(int axis) const { return digests_[axis].value(); }

 private:
  int num_axes_;
  int steps_;
  std::vector<Eigen::VectorXd> u_;          // by axis: the inputs written
  std::vector<std::vector<char>> in_;       // by axis and sample: written?
  std::vector<int> row_count_;              // by axis: samples written
  std::vector<Eigen::VectorXd> applied_;    // by axis: u(0..p-1) as applied
  std::vector<std::vector<int8_t>> held_;   // by axis and sample
  std::vector<Eigen::VectorXd> positions_, velocities_;  // by axis: y(0..p)
  std::vector<InputDigest> digests_;
  std::vector<int> misses_;
};

}  // namespace dlc
