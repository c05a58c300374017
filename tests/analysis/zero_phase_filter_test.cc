// Butterworth design and the zero-phase filter against SciPy's own numbers
// (tests/analysis/scipy_filter_cases.h, written by scipy_filter_cases.py with python3-scipy),
// and the filter's adjoint against its dense matrix.
#include "dlc/analysis/zero_phase_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "dlc/analysis/digital_filter.h"
#include "tests/analysis/scipy_filter_cases.h"

namespace dlc {
namespace {

constexpr double kTolerance = 1e-12;  // relative to the largest value, or absolute below 1

// The generator's signal: the same doubles in Python and C++ (each operation correctly rounded).
Eigen::VectorXd Signal(int n) {
  Eigen::VectorXd x(n);
  for (int k = 0; k < n; ++k) x(k) = ((37 * k) % 101) / 101.0 - 0.5 + 0.01 * k;
  return x;
}

Eigen::VectorXd Vector(const std::vector<double>& values) {
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

void ExpectNear(const Eigen::VectorXd& actual, const std::vector<double>& scipy,
                const std::string& what) {
  const Eigen::VectorXd expected = Vector(scipy);
  ASSERT_EQ(actual.size(), expected.size()) << what;
  const double scale = std::max(1.0, expected.cwiseAbs().maxCoeff());
  EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), kTolerance * scale) << what;
}

TEST(ButterworthLowPass, EqualsScipyButter) {
  for (const scipy_cases::Butterworth& c : scipy_cases::kButterworth) {
    const std::string what = "butter(" + std::to_string(c.order) + ", " +
                             std::to_string(c.cutoff) + ")";
    const DigitalFilter filter = ButterworthLowPass(c.order, c.cutoff);
    ExpectNear(filter.b, c.b, what + " b");
    ExpectNear(filter.a, c.a, what + " a");
  }
}

TEST(ZeroPhaseFilter, EqualsScipyFiltfiltOfButterworth) {
  for (const scipy_cases::Butterworth& c : scipy_cases::kButterworth) {
    const int n = static_cast<int>(c.filtfilt.size());
    const std::string what = "filtfilt(butter(" + std::to_string(c.order) + ", " +
                             std::to_string(c.cutoff) + "), x of " + std::to_string(n) + ")";
    const ZeroPhaseFilter q(ButterworthLowPass(c.order, c.cutoff));
    ExpectNear(q.Apply(Signal(n)), c.filtfilt, what);
  }
}

TEST(ZeroPhaseFilter, EqualsScipyFiltfiltOfFirTaps) {
  for (const scipy_cases::Fir& c : scipy_cases::kFir) {
    const std::string what = "filtfilt(" + std::to_string(c.taps.size()) + " taps, [1], x of " +
                             std::to_string(c.length) + ")";
    const ZeroPhaseFilter q(FirFilter(Vector(c.taps)));
    ExpectNear(q.Apply(Signal(c.length)), c.filtfilt, what);
  }
}

TEST(ZeroPhaseFilter, RefusesASignalNotLongerThanPadlen) {
  const ZeroPhaseFilter q(ButterworthLowPass(2, 0.2));  // padlen 3 · 3 = 9, as SciPy's
  EXPECT_EQ(q.pad_length(), 9);
  EXPECT_EQ(q.min_length(), 10);
  EXPECT_NO_THROW(q.Apply(Signal(10)));
  try {
    q.Apply(Signal(9));
    FAIL() << "a signal of padlen samples was filtered";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("longer than padlen = 9 (at least 10)"),
              std::string::npos)
        << e.what();
  }
}

TEST(ZeroPhaseFilter, IsLinearAndItsTransposeIsItsMatrixTransposed) {
  for (const DigitalFilter& filter :
       {ButterworthLowPass(3, 0.15), ButterworthLowPass(1, 0.7), FirFilter(Vector({1.0, -0.5})),
        FirFilter(Vector({0.2, 0.3, 0.5}))}) {
    const ZeroPhaseFilter q(filter);
    const int n = 37;
    const Eigen::MatrixXd matrix = q.Matrix(n);
    const Eigen::VectorXd x = Signal(n);
    const Eigen::VectorXd y = Signal(n + 5).tail(n).reverse();
    const double scale = matrix.cwiseAbs().maxCoeff();
    EXPECT_LE((matrix * x - q.Apply(x)).cwiseAbs().maxCoeff(), 1e-13 * scale * n);
    EXPECT_LE((matrix.transpose() * y - q.ApplyTransposed(y)).cwiseAbs().maxCoeff(),
              1e-13 * scale * n);
    EXPECT_NEAR(q.Apply(x).dot(y), x.dot(q.ApplyTransposed(y)), 1e-12 * scale * n);
  }
}

TEST(ZeroPhaseFilter, ASingleTapScalesByItsSquare) {
  // SciPy's lfilter_zi refuses one tap; the definition (forward, then backward) gives b² x.
  const ZeroPhaseFilter q(FirFilter(Vector({0.5})));
  const Eigen::VectorXd x = Signal(8);
  EXPECT_EQ(q.Apply(x), Eigen::VectorXd(0.25 * x));
}

TEST(DigitalFilter, RefusesBadDesigns) {
  EXPECT_THROW(ButterworthLowPass(0, 0.2), std::invalid_argument);
  EXPECT_THROW(ButterworthLowPass(kMaxButterworthOrder + 1, 0.2), std::invalid_argument);
  EXPECT_THROW(ButterworthLowPass(2, 0.0), std::invalid_argument);
  EXPECT_THROW(ButterworthLowPass(2, 1.0), std::invalid_argument);
  EXPECT_THROW(ButterworthLowPass(2, std::nan("")), std::invalid_argument);
  EXPECT_THROW(FirFilter(Eigen::VectorXd()), std::invalid_argument);
  EXPECT_THROW(FirFilter(Vector({0.5, INFINITY})), std::invalid_argument);
}

}  // namespace
}  // namespace dlc
