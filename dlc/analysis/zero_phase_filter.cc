#include "dlc/analysis/zero_phase_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace dlc {
namespace {

using Eigen::Index;

// The filter as lfilter sees it: b and a divided by a(0) and, for an IIR filter, zero-padded
// to one length.
DigitalFilter Normalized(DigitalFilter filter, bool fir) {
  if (filter.b.size() == 0 || filter.a.size() == 0) {
    throw std::invalid_argument("zero-phase filter: b and a must not be empty");
  }
  if (filter.a(0) == 0.0) throw std::invalid_argument("zero-phase filter: a(0) must be non-zero");
  const double a0 = filter.a(0);
  if (a0 != 1.0) {
    filter.b = filter.b / a0;
    filter.a = filter.a / a0;
  }
  if (!fir) {
    const Index n = std::max(filter.a.size(), filter.b.size());
    filter.a.conservativeResizeLike(Eigen::VectorXd::Zero(n));
    filter.b.conservativeResizeLike(Eigen::VectorXd::Zero(n));
  }
  return filter;
}

// Solves A x = rhs as LAPACK's dgesv (numpy.linalg.solve) does: LU with partial pivoting
// (first largest |pivot|, the column below it scaled by 1/pivot), then the unit-lower and the
// upper triangular solves.
Eigen::VectorXd SolveAsLapack(Eigen::MatrixXd A, Eigen::VectorXd x) {
  const Index n = A.rows();
  std::vector<Index> pivot(n);
  for (Index k = 0; k < n; ++k) {
    Index best = k;
    for (Index i = k + 1; i < n; ++i) {
      if (std::abs(A(i, k)) > std::abs(A(best, k))) best = i;
    }
    pivot[k] = best;
    if (best != k) A.row(k).swap(A.row(best));
    if (A(k, k) == 0.0) throw std::invalid_argument("lfilter_zi: I - companion(a)ᵀ is singular");
    const double reciprocal = 1.0 / A(k, k);
    for (Index i = k + 1; i < n; ++i) A(i, k) *= reciprocal;
    for (Index j = k + 1; j < n; ++j) {
      const double minus = -A(k, j);
      for (Index i = k + 1; i < n; ++i) A(i, j) += minus * A(i, k);
    }
  }
  for (Index k = 0; k < n; ++k) {
    if (pivot[k] != k) std::swap(x(k), x(pivot[k]));
  }
  for (Index k = 0; k < n; ++k) {
    if (x(k) == 0.0) continue;
    for (Index i = k + 1; i < n; ++i) x(i) -= x(k) * A(i, k);
  }
  for (Index k = n - 1; k >= 0; --k) {
    if (x(k) == 0.0) continue;
    x(k) = x(k) / A(k, k);
    for (Index i = 0; i < k; ++i) x(i) -= x(k) * A(i, k);
  }
  return x;
}

// scipy.signal.lfilter_zi of a normalized filter whose a and b have the same length n.
Eigen::VectorXd LfilterZi(const Eigen::VectorXd& b, const Eigen::VectorXd& a) {
  const Index n = std::max(a.size(), b.size());
  if (n < 2) return Eigen::VectorXd();
  Eigen::VectorXd a_n = Eigen::VectorXd::Zero(n), b_n = Eigen::VectorXd::Zero(n);
  a_n.head(a.size()) = a;
  b_n.head(b.size()) = b;
  // I − companion(a)ᵀ: companion's first row is −a[1:]/a[0], its subdiagonal ones.
  Eigen::MatrixXd i_minus_a = Eigen::MatrixXd::Identity(n - 1, n - 1);
  for (Index i = 0; i < n - 1; ++i) i_minus_a(i, 0) -= -a_n(i + 1) / (1.0 * a_n(0));
  for (Index i = 0; i + 1 < n - 1; ++i) i_minus_a(i, i + 1) -= 1.0;
  Eigen::VectorXd rhs(n - 1);
  for (Index i = 0; i < n - 1; ++i) rhs(i) = b_n(i + 1) - a_n(i + 1) * b_n(0);
  return SolveAsLapack(std::move(i_minus_a), std::move(rhs));
}

// scipy.signal.odd_ext(x, edge).
Eigen::VectorXd OddExtension(const Eigen::VectorXd& x, Index edge) {
  const Index n = x.size();
  Eigen::VectorXd ext(n + 2 * edge);
  for (Index j = 0; j < edge; ++j) ext(j) = 2 * x(0) - x(edge - j);
  ext.segment(edge, n) = x;
  for (Index j = 0; j < edge; ++j) ext(edge + n + j) = 2 * x(n - 1) - x(n - 2 - j);
  return ext;
}

// The transpose of OddExtension: what each sample of x contributed to ext, summed.
Eigen::VectorXd OddExtensionTransposed(const Eigen::VectorXd& ext, Index edge) {
  const Index n = ext.size() - 2 * edge;
  Eigen::VectorXd x = ext.segment(edge, n);
  for (Index j = 0; j < edge; ++j) {
    x(0) += 2 * ext(j);
    x(edge - j) -= ext(j);
    x(n - 1) += 2 * ext(edge + n + j);
    x(n - 2 - j) -= ext(edge + n + j);
  }
  return x;
}

}  // namespace

ZeroPhaseFilter::ZeroPhaseFilter(DigitalFilter filter) {
  fir_ = filter.a.size() == 1;
  filter_ = Normalized(std::move(filter), fir_);
  pad_length_ = 3 * static_cast<int>(std::max(filter_.a.size(), filter_.b.size()));
  zi_ = LfilterZi(filter_.b, filter_.a);
}

void ZeroPhaseFilter::RequireLength(Index n) const {
  if (n <= pad_length_) {
    throw std::invalid_argument("zero-phase filter: the signal has " + std::to_string(n) +
                                " samples; it must be longer than padlen = " +
                                std::to_string(pad_length_) + " (at least " +
                                std::to_string(min_length()) + ")");
  }
}

Eigen::VectorXd ZeroPhaseFilter::Lfilter(const Eigen::VectorXd& x,
                                         const Eigen::VectorXd& zi) const {
  const Eigen::VectorXd& b = filter_.b;
  const Index n = x.size();
  Eigen::VectorXd y(n);
  if (fir_) {
    // numpy.convolve(b, x), each output summed from 0 in the order of x; zi added after.
    const Index taps = b.size();
    for (Index i = 0; i < n; ++i) {
      double sum = 0.0;
      for (Index j = std::min<Index>(i, taps - 1); j >= 0; --j) sum += x(i - j) * b(j);
      y(i) = sum;
    }
    for (Index i = 0; i < std::min<Index>(zi.size(), n); ++i) y(i) += zi(i);
    return y;
  }
  // _sigtools._linear_filter (DOUBLE_filt): the direct form II transposed.
  const Eigen::VectorXd& a = filter_.a;
  const Index len = b.size();
  Eigen::VectorXd z = zi;
  for (Index k = 0; k < n; ++k) {
    const double xn = x(k);
    const double yn = z(0) + b(0) * xn;
    for (Index i = 0; i < len - 2; ++i) z(i) = z(i + 1) + xn * b(i + 1) - yn * a(i + 1);
    z(len - 2) = xn * b(len - 1) - yn * a(len - 1);
    y(k) = yn;
  }
  return y;
}

Eigen::VectorXd ZeroPhaseFilter::StateResponse(Index n) const {
  return Lfilter(Eigen::VectorXd::Zero(n), zi_);
}

Eigen::VectorXd ZeroPhaseFilter::Apply(const Eigen::VectorXd& x) const {
  RequireLength(x.size());
  const Index edge = pad_length_;
  const Eigen::VectorXd ext = OddExtension(x, edge);
  const Eigen::VectorXd forward = Lfilter(ext, zi_ * ext(0));
  const Eigen::VectorXd reversed = forward.reverse();
  const Eigen::VectorXd backward = Lfilter(reversed, zi_ * reversed(0));
  return backward.reverse().segment(edge, x.size());
}

Eigen::VectorXd ZeroPhaseFilter::ApplyTransposed(const Eigen::VectorXd& y) const {
  RequireLength(y.size());
  const Index edge = pad_length_;
  const Index length = y.size() + 2 * edge;
  // Each pass is F w = T w + s w(0): T the filter at rest (lower-triangular Toeplitz, so
  // Tᵀ = J T J with J the reversal) and s its response to the initial state zi. Hence
  // Fᵀ v = J T J v + e₀ ⟨s, v⟩. Apply = cut · J · F · J · F · odd extension.
  const Eigen::VectorXd s = StateResponse(length);
  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(zi_.size());
  auto pass_transposed = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd w = Lfilter(v.reverse(), rest).reverse();
    w(0) += s.dot(v);
    return w;
  };
  Eigen::VectorXd v = Eigen::VectorXd::Zero(length);
  v.segment(edge, y.size()) = y;                         // cutᵀ
  v = pass_transposed(Eigen::VectorXd(v.reverse()));     // Fᵀ Jᵀ
  v = pass_transposed(Eigen::VectorXd(v.reverse()));     // Fᵀ Jᵀ
  return OddExtensionTransposed(v, edge);
}

Eigen::MatrixXd ZeroPhaseFilter::Matrix(int n) const {
  RequireLength(n);
  Eigen::MatrixXd matrix(n, n);
  Eigen::VectorXd unit = Eigen::VectorXd::Zero(n);
  for (int j = 0; j < n; ++j) {
    unit(j) = 1.0;
    matrix.col(j) = Apply(unit);
    unit(j) = 0.0;
  }
  return matrix;
}

}  // namespace dlc
