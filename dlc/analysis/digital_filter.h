#pragma once

#include <Eigen/Dense>

namespace dlc {

/// A linear time-invariant digital filter in transfer-function form, as SciPy's 'ba' output:
///   a(0) y(n) + a(1) y(n-1) + ... = b(0) x(n) + b(1) x(n-1) + ...
/// An FIR filter has a = [1].
struct DigitalFilter {
  Eigen::VectorXd b;  ///< numerator, non-empty
  Eigen::VectorXd a;  ///< denominator, non-empty, a(0) != 0
};

/// The largest Butterworth order ButterworthLowPass() designs: beyond it the 'ba' form loses
/// the digits a Q-filter needs (SciPy recommends second-order sections there).
inline constexpr int kMaxButterworthOrder = 10;

/// scipy.signal.butter(order, cutoff) (digital low-pass, 'ba' output), by SciPy's own steps and
/// in its arithmetic order: buttap's poles −exp(iπm/(2N)), m = −N+1, −N+3, ..., N−1; the
/// cutoff pre-warped to 4 tan(π cutoff / 2) (fs = 2); lp2lp_zpk; bilinear_zpk; zpk2tf (numpy
/// poly by complex convolution, real parts). `cutoff` is a fraction of the Nyquist frequency.
/// Agrees with SciPy to rounding (tests/analysis/zero_phase_filter_test.cc pins it to 1e-12).
/// Throws std::invalid_argument unless 1 <= order <= kMaxButterworthOrder and 0 < cutoff < 1.
DigitalFilter ButterworthLowPass(int order, double cutoff);

/// An FIR filter b = taps, a = [1]. Throws std::invalid_argument when taps is empty or holds a
/// value that is not finite.
DigitalFilter FirFilter(const Eigen::VectorXd& taps);

}  // namespace dlc
