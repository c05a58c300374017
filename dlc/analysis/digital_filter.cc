#include "dlc/analysis/digital_filter.h"

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

namespace dlc {
namespace {

// numpy's complex arithmetic, written out so that the compiler cannot reorder it: the design
// must round as SciPy's does (the test pins it to SciPy's numbers).
struct Complex {
  double re = 0.0, im = 0.0;
};

Complex Times(Complex x, Complex y) {
  return {x.re * y.re - x.im * y.im, x.re * y.im + x.im * y.re};
}

// numpy's CDOUBLE_divide (Smith's algorithm).
Complex Divide(Complex x, Complex y) {
  if (std::abs(y.re) >= std::abs(y.im)) {
    const double rat = y.im / y.re;
    const double scl = 1.0 / (y.re + y.im * rat);
    return {(x.re + x.im * rat) * scl, (x.im - x.re * rat) * scl};
  }
  const double rat = y.re / y.im;
  const double scl = 1.0 / (y.im + y.re * rat);
  return {(x.re * rat + x.im) * scl, (x.im * rat - x.re) * scl};
}

// numpy.poly of complex roots: a = [1]; a = convolve(a, [1, -root]) for each root. Each output
// of the convolution is numpy's complex dot product a[i-1]·(-root) + a[i]·1, summed from 0.
std::vector<Complex> Poly(const std::vector<Complex>& roots) {
  std::vector<Complex> a = {{1.0, 0.0}};
  for (const Complex& root : roots) {
    const Complex minus_root{-root.re, -root.im};
    std::vector<Complex> next(a.size() + 1);
    for (std::size_t i = 0; i < next.size(); ++i) {
      Complex sum{0.0, 0.0};
      if (i >= 1) {
        const Complex term = Times(a[i - 1], minus_root);
        sum = {sum.re + term.re, sum.im + term.im};
      }
      if (i < a.size()) {
        const Complex term = Times(a[i], {1.0, 0.0});
        sum = {sum.re + term.re, sum.im + term.im};
      }
      next[i] = sum;
    }
    a = std::move(next);
  }
  return a;
}

}  // namespace

DigitalFilter ButterworthLowPass(int order, double cutoff) {
  if (order < 1 || order > kMaxButterworthOrder) {
    throw std::invalid_argument("Butterworth order must be 1.." +
                                std::to_string(kMaxButterworthOrder) + " (got " +
                                std::to_string(order) + ")");
  }
  if (!(cutoff > 0.0 && cutoff < 1.0)) {
    throw std::invalid_argument("Butterworth cutoff must be 0 < cutoff < 1, a fraction of the "
                                "Nyquist frequency");
  }
  const int n = order;
  const double pi = M_PI;
  // buttap: p = -exp(1j * pi * m / (2 * N)). numpy divides the complex 1j·π·m by 2N as
  // (π m)·(1/(2N)) (Smith's algorithm with a real divisor); exp(iθ) = cos θ + i sin θ.
  std::vector<Complex> poles;
  for (int m = -n + 1; m < n; m += 2) {
    const Complex angle = Divide({0.0, pi * m}, {2.0 * n, 0.0});
    poles.push_back({-std::cos(angle.im), -std::sin(angle.im)});
  }
  // iirfilter: pre-warp with fs = 2: warped = 2 * fs * tan(pi * Wn / fs).
  const double fs = 2.0;
  const double warped = 2.0 * fs * std::tan(pi * cutoff / fs);
  // lp2lp_zpk: p_lp = wo * p; k_lp = k * wo**degree (no zeros: degree = N).
  for (Complex& p : poles) p = Times({warped, 0.0}, p);
  const double k_lp = 1.0 * std::pow(warped, n);
  // bilinear_zpk: p_z = (fs2 + p) / (fs2 - p); N zeros at -1; k_z = k * real(1 / prod(fs2 - p)).
  const double fs2 = 2.0 * fs;
  std::vector<Complex> poles_z;
  Complex product{1.0, 0.0};
  for (const Complex& p : poles) {
    poles_z.push_back(Divide({fs2 + p.re, 0.0 + p.im}, {fs2 - p.re, 0.0 - p.im}));
    product = Times(product, {fs2 - p.re, 0.0 - p.im});
  }
  const double k_z = k_lp * Divide({1.0, 0.0}, product).re;
  // zpk2tf: b = k * poly(zeros at -1) (binomial coefficients, exact), a = real(poly(p_z)).
  DigitalFilter filter;
  filter.b.resize(n + 1);
  double binomial = 1.0;
  for (int i = 0; i <= n; ++i) {
    filter.b(i) = k_z * binomial;
    binomial = binomial * (n - i) / (i + 1);
  }
  const std::vector<Complex> a = Poly(poles_z);
  filter.a.resize(n + 1);
  for (int i = 0; i <= n; ++i) filter.a(i) = a[i].re;
  return filter;
}

DigitalFilter FirFilter(const Eigen::VectorXd& taps) {
  if (taps.size() == 0) throw std::invalid_argument("FIR taps must not be empty");
  if (!taps.allFinite()) throw std::invalid_argument("FIR taps must be finite numbers");
  return {taps, Eigen::VectorXd::Ones(1)};
}

}  // namespace dlc
