#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace dlc {

/// How late each step of a clocked loop ran: the time from a step's deadline to when it
/// actually ran, in seconds, >= 0 (a negative lateness, a step early, counts as 0).
///
/// A histogram, so that its memory is fixed at construction and independent of the number of
/// samples (a real-time plant records p · repetitions of them, p up to 100,000):
///   - [0, 100 ms): 100,000 bins 1 µs wide;
///   - [100 ms, 100 ms · 2^24 ≈ 19 days): 64 bins per octave, each 1/64 (1.6 %) of its octave's
///     start wide (1.6 ms at 100 ms, 3.1 ms at 200 ms, 100 ms at 10 s);
///   - beyond: one open bin, whose quantiles are max().
/// About 0.8 MB, allocated (and zeroed) by the constructor; Record() allocates nothing and is
/// O(1), so it may run inside the clocked loop. max() and count() are exact, mean() is the mean
/// of the recorded values (to floating-point summation). Not synchronized: one thread records;
/// stats kept per thread combine with Merge().
class LatenessStats {
 public:
  /// Width of the bins below kLinearRange.
  static constexpr double kLinearBinWidth = 1e-6;
  /// End of the 1 µs bins, in seconds.
  static constexpr double kLinearRange = 0.1;
  /// Bins per octave from kLinearRange on.
  static constexpr int kLogBinsPerOctave = 64;
  /// The log bins end at kLinearRange · 2^kLogOctaves.
  static constexpr int kLogOctaves = 24;

  LatenessStats();

  /// Records one step `lateness_seconds` late. Negative values (and -0) count as 0.
  /// Throws std::invalid_argument for NaN or an infinity.
  void Record(double lateness_seconds);
  /// As above, and counts one overrun when lateness >= period: the step ran so late that it
  /// lost at least one whole sample slot (one overrun however many slots it lost).
  /// Throws std::invalid_argument unless period is finite and > 0.
  void Record(double lateness_seconds, double period_seconds);
  /// Record() of a std::chrono duration (any duration converts: nanoseconds, steady_clock's).
  void Record(std::chrono::duration<double> lateness) { Record(lateness.count()); }
  /// Record(lateness, period) of std::chrono durations.
  void Record(std::chrono::duration<double> lateness, std::chrono::duration<double> period) {
    Record(lateness.count(), period.count());
  }

  /// The number of samples recorded.
  std::uint64_t count() const { return count_; }
  /// The samples recorded with a period that were at least that period late.
  std::uint64_t overruns() const { return overruns_; }
  /// The largest lateness recorded (after clamping), in seconds, exactly; 0 when count() == 0.
  double max() const { return max_; }
  /// The mean lateness in seconds; 0 when count() == 0.
  double mean() const;

  /// The q-quantile of the recorded lateness, in seconds: the exact quantile x is the sample
  /// of rank ceil(q · count()) (1-based, at least 1) in ascending order, so q = 0 is the
  /// smallest and q = 1 the largest. Returns min(upper edge of x's bin, max()), hence
  ///   x <= Quantile(q) <= x + BinWidth(x)
  /// (never below the exact value, at most one bin above it: 1 µs below 100 ms), up to the
  /// rounding of a bin edge (~1e-16 relative); beyond the log bins Quantile(q) is max().
  /// Quantile(1) == max(). Returns 0 when count() == 0.
  /// Throws std::invalid_argument unless 0 <= q <= 1. O(number of bins).
  double Quantile(double q) const;

  /// The width of the bin that holds `lateness_seconds` (clamped as in Record()): the error
  /// bound of Quantile() at that value. Infinity beyond the log bins.
  static double BinWidth(double lateness_seconds);

  /// Adds every sample of `other` (counts, overruns, sum and max): afterwards this equals the
  /// stats of recording both sets of samples into one.
  void Merge(const LatenessStats& other);
  /// Forgets every sample; keeps the memory.
  void Reset();

  /// One line, e.g. "steps timed 5100, lateness p50 12 us, p99 85 us, max 1.2 ms, overruns 0"
  /// (quantiles and max with 3 significant digits in us, ms or s); "steps timed 0" when empty.
  std::string Summary() const;

 private:
  static int BinOf(double lateness_seconds);
  static double UpperEdge(int bin);

  std::vector<std::uint64_t> bins_;
  std::uint64_t count_ = 0;
  std::uint64_t overruns_ = 0;
  double sum_ = 0.0;
  double max_ = 0.0;
};

}  // namespace dlc
