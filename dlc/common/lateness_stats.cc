#include "dlc/common/lateness_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "dlc/common/text_format.h"

namespace dlc {
namespace {

constexpr double kBinsPerSecond = 1e6;  // 1 / kLinearBinWidth, exact
constexpr int kLinearBins = 100000;     // kLinearRange · kBinsPerSecond
static_assert(LatenessStats::kLinearRange * kBinsPerSecond == kLinearBins);
constexpr int kLogBins = LatenessStats::kLogOctaves * LatenessStats::kLogBinsPerOctave;
constexpr int kOverflowBin = kLinearBins + kLogBins;
constexpr int kNumBins = kOverflowBin + 1;

// A lateness as people read it: 3 significant digits in us, ms or s ("12 us", "1.2 ms").
std::string FormatLateness(double seconds) {
  if (seconds < 999.5e-6) return FormatNumber(seconds * 1e6, 3) + " us";
  if (seconds < 0.9995) return FormatNumber(seconds * 1e3, 3) + " ms";
  return FormatNumber(seconds, 3) + " s";
}

// NaN and the infinities throw; negative values (and -0) become 0.
double Clamped(double lateness_seconds) {
  if (!std::isfinite(lateness_seconds)) {
    throw std::invalid_argument("lateness stats: a lateness must be finite (got " +
                                FormatNumber(lateness_seconds) + " s)");
  }
  return lateness_seconds > 0.0 ? lateness_seconds : 0.0;
}

}  // namespace

LatenessStats::LatenessStats() : bins_(kNumBins, 0) {}

int LatenessStats::BinOf(double lateness_seconds) {
  const double scaled = lateness_seconds * kBinsPerSecond;
  if (scaled < kLinearBins) return static_cast<int>(scaled);
  // [kLinearRange · 2^octave, kLinearRange · 2^(octave + 1)), 64 equal bins.
  const double ratio = std::max(lateness_seconds / kLinearRange, 1.0);
  int exponent = 0;
  const double mantissa = std::frexp(ratio, &exponent);  // ratio = mantissa · 2^exponent
  const int octave = exponent - 1;                       // mantissa in [0.5, 1)
  if (octave >= kLogOctaves) return kOverflowBin;
  const int sub = std::min(static_cast<int>((2.0 * mantissa - 1.0) * kLogBinsPerOctave),
                           kLogBinsPerOctave - 1);
  return kLinearBins + octave * kLogBinsPerOctave + sub;
}

double LatenessStats::UpperEdge(int bin) {
  if (bin < kLinearBins) return (bin + 1) / kBinsPerSecond;
  if (bin >= kOverflowBin) return std::numeric_limits<double>::infinity();
  const int octave = (bin - kLinearBins) / kLogBinsPerOctave;
  const int sub = (bin - kLinearBins) % kLogBinsPerOctave;
  return kLinearRange * std::ldexp(1.0 + (sub + 1.0) / kLogBinsPerOctave, octave);
}

double LatenessStats::BinWidth(double lateness_seconds) {
  const int bin = BinOf(Clamped(lateness_seconds));
  if (bin < kLinearBins) return kLinearBinWidth;
  if (bin >= kOverflowBin) return std::numeric_limits<double>::infinity();
  const int octave = (bin - kLinearBins) / kLogBinsPerOctave;
  return kLinearRange * std::ldexp(1.0 / kLogBinsPerOctave, octave);
}

void LatenessStats::Record(double lateness_seconds) {
  const double lateness = Clamped(lateness_seconds);
  ++bins_[BinOf(lateness)];
  ++count_;
  sum_ += lateness;
  max_ = std::max(max_, lateness);
}

void LatenessStats::Record(double lateness_seconds, double period_seconds) {
  if (!(std::isfinite(period_seconds) && period_seconds > 0.0)) {
    throw std::invalid_argument("lateness stats: a period must be finite and > 0 (got " +
                                FormatNumber(period_seconds) + " s)");
  }
  Record(lateness_seconds);
  if (lateness_seconds >= period_seconds) ++overruns_;
}

double LatenessStats::mean() const {
  return count_ == 0 ? 0.0 : sum_ / static_cast<double>(count_);
}

double LatenessStats::Quantile(double q) const {
  if (!(q >= 0.0 && q <= 1.0)) {
    throw std::invalid_argument("lateness stats: a quantile needs 0 <= q <= 1 (got " +
                                FormatNumber(q) + ")");
  }
  if (count_ == 0) return 0.0;
  const double n = static_cast<double>(count_);
  const std::uint64_t rank =
      std::clamp<std::uint64_t>(static_cast<std::uint64_t>(std::ceil(q * n)), 1, count_);
  std::uint64_t below = 0;
  for (int bin = 0; bin < kNumBins; ++bin) {
    below += bins_[bin];
    if (below >= rank) return std::min(UpperEdge(bin), max_);
  }
  return max_;  // not reached: the bins hold count_ samples
}

void LatenessStats::Merge(const LatenessStats& other) {
  for (int bin = 0; bin < kNumBins; ++bin) bins_[bin] += other.bins_[bin];
  count_ += other.count_;
  overruns_ += other.overruns_;
  sum_ += other.sum_;
  max_ = std::max(max_, other.max_);
}

void LatenessStats::Reset() {
  std::fill(bins_.begin(), bins_.end(), 0);
  count_ = 0;
  overruns_ = 0;
  sum_ = 0.0;
  max_ = 0.0;
}

std::string LatenessStats::Summary() const {
  if (count_ == 0) return "steps timed 0";
  return "steps timed " + std::to_string(count_) + ", lateness p50 " +
         FormatLateness(Quantile(0.5)) + ", p99 " + FormatLateness(Quantile(0.99)) + ", max " +
         FormatLateness(max_) + ", overruns " + std::to_string(overruns_);
}

}  // namespace dlc
