#include "dlc/plot/axis_ticks.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace dlc {
namespace {

// The "nice" step nearest above `raw`: 1, 2 or 5 × 10^k.
double NiceStep(double raw) {
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double residual = raw / magnitude;
  const double nice = residual <= 1.0 ? 1.0 : residual <= 2.0 ? 2.0 : residual <= 5.0 ? 5.0 : 10.0;
  return nice * magnitude;
}

// "1e-05" -> "1e-5", "2.5e+06" -> "2.5e6": the exponent without its '+' and leading zeros.
std::string TrimExponent(std::string text) {
  const size_t e = text.find('e');
  if (e == std::string::npos) return text;
  std::string mantissa = text.substr(0, e);
  std::string exponent = text.substr(e + 1);
  const bool negative = !exponent.empty() && exponent[0] == '-';
  if (!exponent.empty() && (exponent[0] == '-' || exponent[0] == '+')) exponent.erase(0, 1);
  while (exponent.size() > 1 && exponent[0] == '0') exponent.erase(0, 1);
  return mantissa + "e" + (negative ? "-" : "") + exponent;
}

}  // namespace

AxisTicks LinearTicks(double lo, double hi, int target, bool widen) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi || target < 2) {
    throw std::invalid_argument("LinearTicks: needs finite lo <= hi and target >= 2");
  }
  // A range below what doubles resolve at its magnitude is one value: ticks counted from
  // lo / step would then be too large for `i += 1` to step through.
  if (hi - lo <= 1e-9 * std::max(std::abs(lo), std::abs(hi))) {
    const double mid = lo / 2 + hi / 2;
    const double half = mid == 0.0 ? 1.0 : std::max(std::abs(mid) * 0.1, DBL_MIN);
    lo = mid - half;
    hi = mid + half;
  }
  // (hi - lo) / target overflows for ranges near ±DBL_MAX; this form does not.
  const double step = NiceStep(hi / target - lo / target);
  AxisTicks ticks;
  ticks.step = step;
  double first = widen ? std::floor(lo / step) : std::ceil(lo / step - 1e-9);
  double last = widen ? std::ceil(hi / step) : std::floor(hi / step + 1e-9);
  ticks.min = widen ? first * step : lo;
  ticks.max = widen ? last * step : hi;
  if (!std::isfinite(ticks.min) || !std::isfinite(ticks.max)) {  // widened beyond DBL_MAX
    ticks.min = lo;
    ticks.max = hi;
    first = std::ceil(lo / step);
    last = std::floor(hi / step);
  }
  if (!(step > 0.0) || !std::isfinite(step) || !(last - first <= 4.0 * target)) {
    // A range the doubles cannot divide into steps (denormals): its two ends are its ticks.
    return {lo, hi, {lo, hi}, hi - lo};
  }
  for (double i = first; i <= last; i += 1.0) {
    const double value = i * step;  // a multiple of the step, so zero is exactly 0
    ticks.values.push_back(std::min(std::max(value, ticks.min), ticks.max));
  }
  return ticks;
}

AxisTicks LogTicks(double lo, double hi, int max_ticks) {
  if (!(lo > 0.0) || !std::isfinite(hi) || lo > hi || max_ticks < 2) {
    throw std::invalid_argument("LogTicks: needs finite 0 < lo <= hi and max_ticks >= 2");
  }
  int first = static_cast<int>(std::floor(std::log10(lo)));
  int last = static_cast<int>(std::ceil(std::log10(hi)));
  if (first == last) ++last;
  const int decades = last - first;
  const int stride = (decades + max_ticks - 1) / (max_ticks - 1);  // ceil(decades / (max - 1))
  // The range: the data's whole decades (log10 may round: never short of the data), or, where
  // a power of ten is no longer a double (below 10^-323, above 10^308), the smallest and the
  // largest double, which still hold the data.
  AxisTicks ticks;
  ticks.step = stride;
  ticks.min = std::pow(10.0, first);
  if (ticks.min > lo) ticks.min = std::pow(10.0, first - 1);
  if (ticks.min == 0.0) ticks.min = DBL_TRUE_MIN;
  ticks.max = std::pow(10.0, last);
  if (ticks.max < hi) ticks.max = std::pow(10.0, last + 1);
  if (std::isinf(ticks.max)) ticks.max = DBL_MAX;
  // The ticks: the multiples of the stride, so that they stay 10^0, 10^-3, ...; the range
  // widened to the next ones around it where those are still doubles.
  const int low = static_cast<int>(std::floor(static_cast<double>(first) / stride)) * stride;
  const int high = static_cast<int>(std::ceil(static_cast<double>(last) / stride)) * stride;
  if (const double widened = std::pow(10.0, low); widened > 0.0) {
    ticks.min = std::min(ticks.min, widened);
  }
  if (const double widened = std::pow(10.0, high); std::isfinite(widened)) {
    ticks.max = std::max(ticks.max, widened);
  }
  for (int d = low; d <= high; d += stride) {
    const double value = std::pow(10.0, d);
    if (value >= ticks.min && value <= ticks.max) ticks.values.push_back(value);
  }
  return ticks;
}

std::string LinearTickLabel(double value, double step) {
  if (std::abs(value) < step * 1e-6) return "0";  // not "-0" or "1e-17" from rounding
  char buffer[40];
  // Plain decimals when they are few ("10", not "1e1"; "0.05"), else the shortest %g.
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  if (decimals <= 4 && std::abs(value) < 1e6) {
    std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
    return buffer;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, value);
    if (std::abs(std::strtod(buffer, nullptr) - value) <= step * 1e-3) break;
  }
  return TrimExponent(buffer);
}

}  // namespace dlc
