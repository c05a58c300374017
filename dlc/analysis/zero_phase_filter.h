#pragma once

#include <Eigen/Dense>

#include "dlc/analysis/digital_filter.h"

namespace dlc {

/// A filter applied forward and backward, with no phase shift: exactly scipy.signal.filtfilt(b,
/// a, x) with its defaults (padtype 'odd', padlen 3·max(len(a), len(b)), method 'pad'), in
/// SciPy's arithmetic order:
///   1. x is extended at each end by padlen samples, odd about its end sample (odd_ext):
///      2 x(0) − x(padlen..1) before, 2 x(n−1) − x(n−2..n−1−padlen) after;
///   2. lfilter runs forward over it from the initial state lfilter_zi(b, a) · ext(0) (the
///      state of a step response at rest), then backward over the result from
///      lfilter_zi · (its last sample);
///   3. the padlen samples at each end are dropped.
/// The map x ↦ Apply(x) is linear, so a Q-filter is a p×p matrix (Matrix()), and its adjoint
/// (ApplyTransposed()) is the same steps transposed in reverse order, at the same cost.
class ZeroPhaseFilter {
 public:
  /// Throws std::invalid_argument when b or a is empty or a(0) is zero.
  explicit ZeroPhaseFilter(DigitalFilter filter);

  /// padlen: x must be longer than it. 3·max(len(a), len(b)).
  int pad_length() const { return pad_length_; }
  /// The shortest signal Apply() takes: pad_length() + 1.
  int min_length() const { return pad_length_ + 1; }
  /// filtfilt(b, a, x). Throws std::invalid_argument, as SciPy's "The length of the input
  /// vector x must be greater than padlen", unless x.size() >= min_length().
  Eigen::VectorXd Apply(const Eigen::VectorXd& x) const;
  /// Applyᵀ y: the adjoint, ⟨Apply(x), y⟩ = ⟨x, ApplyTransposed(y)⟩, matrix-free (each step's
  /// transpose: the cut's zero padding, lfilter's transpose as lfilter of the reversed signal
  /// plus its initial state's term, the odd extension's sums). Same precondition.
  Eigen::VectorXd ApplyTransposed(const Eigen::VectorXd& y) const;
  /// The n×n matrix of Apply (Apply of each unit vector): O(n²) memory, for tests and the dense
  /// analysis. Precondition as Apply's.
  Eigen::MatrixXd Matrix(int n) const;

  /// scipy.signal.lfilter_zi(b, a): the state of lfilter after a unit step at rest, solved as
  /// SciPy does ((I − companion(a)ᵀ) zi = b[1:] − a[1:] b[0], LU with partial pivoting); empty
  /// for a single-tap filter (SciPy's lfilter_zi refuses that one; its filtfilt would be b²x).
  const Eigen::VectorXd& initial_state() const { return zi_; }
  /// The normalized filter (b and a divided by a(0), as lfilter does).
  const DigitalFilter& filter() const { return filter_; }

 private:
  void RequireLength(Eigen::Index n) const;
  // scipy.signal.lfilter(b, a, x, zi=zi): the direct form II transposed, or for an FIR filter
  // the full convolution with zi added to its first samples.
  Eigen::VectorXd Lfilter(const Eigen::VectorXd& x, const Eigen::VectorXd& zi) const;
  // lfilter's response to zi alone (zero input) over n samples: what its initial state adds.
  Eigen::VectorXd StateResponse(Eigen::Index n) const;

  DigitalFilter filter_;  // normalized, b and a of equal length (zero-padded) unless FIR
  bool fir_ = false;
  int pad_length_ = 0;
  Eigen::VectorXd zi_;
};

}  // namespace dlc
