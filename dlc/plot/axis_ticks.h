#pragma once

#include <string>
#include <vector>

namespace dlc {

/// The ticks of one plot axis: the range drawn and the values marked in it.
struct AxisTicks {
  double min = 0.0;  ///< the range drawn: min < max
  double max = 1.0;  ///< the range's upper end
  std::vector<double> values;  ///< ascending, each within [min, max]
  /// Linear: the spacing of the values (1, 2 or 5 × 10^k). Log: the decades between them.
  double step = 1.0;
};

/// Ticks for data in [lo, hi] on a linear axis: about `target` values (at least 2) spaced by
/// 1, 2 or 5 × 10^k. With `widen`, the range grows to the whole steps around the data (gnuplot's
/// autoscale); without, it is [lo, hi] itself, ticks only inside. A single value (lo == hi, or
/// a range narrower than 1e-9 of its magnitude) gets a range of ±10 % around it; near ±DBL_MAX
/// the range is not widened beyond what a double holds. Preconditions (std::invalid_argument): lo and hi finite, lo <= hi,
/// target >= 2.
AxisTicks LinearTicks(double lo, double hi, int target, bool widen = true);

/// Ticks at powers of ten for positive data in [lo, hi]: the range is the whole decades around
/// the data (widened to whole strides where those are still doubles), and the values every
/// decade, or every n-th so that there are at most `max_ticks`. The range always holds
/// [lo, hi]: where the next power of ten is no double (above 10^308, below 10^-323) it ends at
/// DBL_MAX or the smallest denormal instead, and then holds the ticks within it.
/// Preconditions (std::invalid_argument): 0 < lo <= hi, both finite, max_ticks >= 2.
AxisTicks LogTicks(double lo, double hi, int max_ticks);

/// A linear tick's label with as few digits as its step needs: plain decimals while they are
/// at most four ("0", "10", "0.05", "-1.5"), else the shortest %g with a short exponent
/// ("2e-5", "2.5e6"). Every label reads back within step / 1000 of
/// `value`.
std::string LinearTickLabel(double value, double step);

}  // namespace dlc
