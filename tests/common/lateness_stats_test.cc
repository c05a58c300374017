// LatenessStats: quantiles within one bin of the exact ones, max, mean and count exact, merge,
// overruns, the empty and the huge cases, the summary line.

#include "dlc/common/lateness_stats.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace dlc {
namespace {

using namespace std::chrono_literals;

// Bin edges are computed in floating point; this is far below any bin's width.
constexpr double kEdgeRounding = 1e-12;

// Lateness as a clocked loop sees it: mostly tens of microseconds, some milliseconds, a few
// early steps (negative), a few multi-second stalls.
std::vector<double> RandomLateness(int count, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::exponential_distribution<double> typical(1.0 / 20e-6);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> samples;
  samples.reserve(count);
  for (int i = 0; i < count; ++i) {
    const double kind = uniform(random);
    if (kind < 0.90) {
      samples.push_back(typical(random));
    } else if (kind < 0.97) {
      samples.push_back(uniform(random) * 0.1);  // up to 100 ms
    } else if (kind < 0.99) {
      samples.push_back(0.1 * std::pow(500.0, uniform(random)));  // 100 ms .. 50 s, log-uniform
    } else {
      samples.push_back(-uniform(random) * 1e-3);  // early: counts as 0
    }
  }
  return samples;
}

// The samples as LatenessStats keeps them (negative ones as 0), in ascending order.
std::vector<double> SortedClamped(std::vector<double> samples) {
  for (double& sample : samples) sample = std::max(sample, 0.0);
  std::sort(samples.begin(), samples.end());
  return samples;
}

// The exact q-quantile as LatenessStats defines it: the sample of rank ceil(q n), at least 1.
double ExactQuantile(const std::vector<double>& sorted, double q) {
  const double n = static_cast<double>(sorted.size());
  const auto rank =
      std::clamp<std::size_t>(static_cast<std::size_t>(std::ceil(q * n)), 1, sorted.size());
  return sorted[rank - 1];
}

std::vector<double> Quantiles() {
  std::vector<double> qs = {0.0, 1e-4, 0.001, 0.01, 0.1, 0.25, 0.5, 0.75, 0.9, 0.95,
                            0.97, 0.98, 0.99, 0.995, 0.999, 0.9999, 1.0};
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int i = 0; i < 200; ++i) qs.push_back(uniform(random));
  return qs;
}

TEST(LatenessStatsTest, BinWidthIsTheStatedResolution) {
  EXPECT_EQ(LatenessStats::BinWidth(0.0), 1e-6);
  EXPECT_EQ(LatenessStats::BinWidth(-1.0), 1e-6);
  EXPECT_EQ(LatenessStats::BinWidth(50e-6), 1e-6);
  EXPECT_EQ(LatenessStats::BinWidth(0.0999), 1e-6);
  EXPECT_DOUBLE_EQ(LatenessStats::BinWidth(0.1), 0.1 / 64);
  EXPECT_DOUBLE_EQ(LatenessStats::BinWidth(0.25), 0.2 / 64);
  EXPECT_DOUBLE_EQ(LatenessStats::BinWidth(10.0), 6.4 / 64);
  EXPECT_EQ(LatenessStats::BinWidth(0.1 * std::ldexp(1.0, 24) * 1.01),
            std::numeric_limits<double>::infinity());
}

TEST(LatenessStatsTest, QuantilesAreWithinOneBinAboveTheExactOnes) {
  const std::vector<double> samples = RandomLateness(200000, 20240611);
  LatenessStats stats;
  for (const double sample : samples) stats.Record(sample);
  ASSERT_EQ(stats.count(), samples.size());
  const std::vector<double> sorted = SortedClamped(samples);
  for (const double q : Quantiles()) {
    const double exact = ExactQuantile(sorted, q);
    const double estimate = stats.Quantile(q);
    EXPECT_GE(estimate, exact - kEdgeRounding) << "q = " << q;
    EXPECT_LE(estimate, exact + LatenessStats::BinWidth(exact) + kEdgeRounding)
        << "q = " << q << ", exact " << exact;
    if (exact < LatenessStats::kLinearRange) {
      EXPECT_LE(estimate - exact, 1e-6 + kEdgeRounding) << "q = " << q;
    }
  }
  EXPECT_EQ(stats.Quantile(0.0), stats.Quantile(1e-9));  // the smallest sample's bin
  EXPECT_EQ(stats.Quantile(1.0), sorted.back());
}

TEST(LatenessStatsTest, MaxAndCountAreExactMeanIsTheMean) {
  const std::vector<double> samples = RandomLateness(50000, 3);
  LatenessStats stats;
  double max = 0.0;
  double sum = 0.0;
  for (const double sample : samples) {
    stats.Record(sample);
    max = std::max(max, sample);
    sum += std::max(sample, 0.0);
  }
  EXPECT_EQ(stats.count(), samples.size());
  EXPECT_EQ(stats.max(), max);  // bit for bit
  EXPECT_EQ(stats.Quantile(1.0), max);
  EXPECT_NEAR(stats.mean(), sum / samples.size(), 1e-12 * std::abs(sum / samples.size()));
  EXPECT_EQ(stats.overruns(), 0u);  // no period given
}

TEST(LatenessStatsTest, EmptyStatsAreZero) {
  LatenessStats stats;
  EXPECT_EQ(stats.count(), 0u);
  EXPECT_EQ(stats.overruns(), 0u);
  EXPECT_EQ(stats.max(), 0.0);
  EXPECT_EQ(stats.mean(), 0.0);
  EXPECT_EQ(stats.Quantile(0.0), 0.0);
  EXPECT_EQ(stats.Quantile(0.5), 0.0);
  EXPECT_EQ(stats.Quantile(1.0), 0.0);
  EXPECT_EQ(stats.Summary(), "steps timed 0");
}

TEST(LatenessStatsTest, NegativeLatenessCountsAsZero) {
  LatenessStats stats;
  stats.Record(-5.0);
  stats.Record(-0.0);
  stats.Record(-3us);
  EXPECT_EQ(stats.count(), 3u);
  EXPECT_EQ(stats.max(), 0.0);
  EXPECT_EQ(stats.mean(), 0.0);
  EXPECT_EQ(stats.Quantile(0.5), 0.0);  // min(bin edge, max)
  EXPECT_EQ(stats.Quantile(1.0), 0.0);
  EXPECT_FALSE(std::signbit(stats.max()));
}

TEST(LatenessStatsTest, RefusesNonFiniteLatenessAndBadQuantiles) {
  LatenessStats stats;
  stats.Record(1e-3);
  EXPECT_THROW(stats.Record(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(stats.Record(std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(stats.Record(-std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_EQ(stats.count(), 1u);  // a refused sample changes nothing
  EXPECT_EQ(stats.max(), 1e-3);
  EXPECT_THROW(stats.Quantile(-0.01), std::invalid_argument);
  EXPECT_THROW(stats.Quantile(1.01), std::invalid_argument);
  EXPECT_THROW(stats.Quantile(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

TEST(LatenessStatsTest, ChronoDurationsAreSeconds) {
  LatenessStats from_chrono;
  LatenessStats from_seconds;
  from_chrono.Record(12us);
  from_chrono.Record(std::chrono::steady_clock::duration(3ms), 1ms);
  from_chrono.Record(std::chrono::nanoseconds(2500));
  from_seconds.Record(12e-6);
  from_seconds.Record(3e-3, 1e-3);
  from_seconds.Record(2.5e-6);
  EXPECT_EQ(from_chrono.count(), 3u);
  EXPECT_EQ(from_chrono.overruns(), 1u);
  EXPECT_DOUBLE_EQ(from_chrono.max(), 3e-3);
  for (const double q : {0.0, 0.4, 0.5, 0.9, 1.0}) {
    EXPECT_DOUBLE_EQ(from_chrono.Quantile(q), from_seconds.Quantile(q)) << q;
  }
}

TEST(LatenessStatsTest, MergeEqualsRecordingAll) {
  const std::vector<double> samples = RandomLateness(100000, 11);
  const double period = 20e-3;
  LatenessStats all;
  LatenessStats first;
  LatenessStats second;
  std::mt19937_64 random(5);
  std::bernoulli_distribution to_first(0.3);
  for (const double sample : samples) {
    all.Record(sample, period);
    (to_first(random) ? first : second).Record(sample, period);
  }
  ASSERT_GT(first.count(), 0u);
  ASSERT_GT(second.count(), 0u);
  LatenessStats merged;  // merging into empty stats, then the second half
  merged.Merge(first);
  merged.Merge(second);
  EXPECT_EQ(merged.count(), all.count());
  EXPECT_EQ(merged.overruns(), all.overruns());
  EXPECT_GT(all.overruns(), 0u);
  EXPECT_EQ(merged.max(), all.max());
  EXPECT_NEAR(merged.mean(), all.mean(), 1e-12 * all.mean());
  for (const double q : Quantiles()) EXPECT_EQ(merged.Quantile(q), all.Quantile(q)) << q;
  EXPECT_EQ(merged.Summary(), all.Summary());

  LatenessStats empty;
  merged.Merge(empty);
  EXPECT_EQ(merged.count(), all.count());
  EXPECT_EQ(merged.Quantile(0.5), all.Quantile(0.5));
}

TEST(LatenessStatsTest, ResetForgetsEverything) {
  LatenessStats stats;
  for (const double sample : RandomLateness(1000, 2)) stats.Record(sample, 1e-3);
  ASSERT_GT(stats.overruns(), 0u);
  stats.Reset();
  EXPECT_EQ(stats.count(), 0u);
  EXPECT_EQ(stats.overruns(), 0u);
  EXPECT_EQ(stats.max(), 0.0);
  EXPECT_EQ(stats.mean(), 0.0);
  EXPECT_EQ(stats.Quantile(1.0), 0.0);
  EXPECT_EQ(stats.Summary(), "steps timed 0");
  stats.Record(7e-6);
  EXPECT_EQ(stats.count(), 1u);
  EXPECT_EQ(stats.Quantile(0.5), 7e-6);  // min(upper edge 8 us, max)
}

TEST(LatenessStatsTest, CountsOneOverrunPerStepAtLeastOnePeriodLate) {
  LatenessStats stats;
  const double period = 1e-3;
  stats.Record(0.0, period);
  stats.Record(0.5e-3, period);
  stats.Record(0.999e-3, period);
  stats.Record(1e-3, period);     // exactly one period late: lost its slot
  stats.Record(25e-3, period);    // 25 slots lost: still one overrun (one step)
  stats.Record(-2e-3, period);    // early
  stats.Record(5e-3);             // no period: never an overrun
  stats.Record(1500us, 1ms);
  EXPECT_EQ(stats.count(), 8u);
  EXPECT_EQ(stats.overruns(), 3u);
  EXPECT_THROW(stats.Record(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(stats.Record(1.0, -1e-3), std::invalid_argument);
  EXPECT_THROW(stats.Record(1.0, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
  EXPECT_THROW(stats.Record(1.0, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  EXPECT_EQ(stats.count(), 8u);  // refused samples change nothing
  EXPECT_EQ(stats.overruns(), 3u);
}

TEST(LatenessStatsTest, HugeLatenessLandsInMaxAndTheTopQuantile) {
  LatenessStats stats;
  for (int i = 0; i < 1000; ++i) stats.Record(10.5e-6 + i * 1e-8);  // 10.5 .. 20.49 us
  stats.Record(10s);
  EXPECT_EQ(stats.count(), 1001u);
  EXPECT_EQ(stats.max(), 10.0);
  EXPECT_EQ(stats.Quantile(1.0), 10.0);
  EXPECT_LE(stats.Quantile(0.999), 21e-6);        // rank 1000: the largest small one
  EXPECT_DOUBLE_EQ(stats.Quantile(0.5), 16e-6);   // rank 501: 15.5 us, bin [15, 16) us
  EXPECT_NE(stats.Summary().find("max 10 s"), std::string::npos) << stats.Summary();

  // Beyond the log bins (~19 days) the top bin is open; its quantiles are the exact max.
  stats.Record(1e9);
  EXPECT_EQ(stats.max(), 1e9);
  EXPECT_EQ(stats.Quantile(1.0), 1e9);
  EXPECT_EQ(stats.Quantile(1001.5 / 1002.0), 1e9);  // rank 1002
  // Rank 1001, the 10 s step, is no longer the max: the upper edge of its log bin.
  const double ten_seconds = stats.Quantile(1000.5 / 1002.0);
  EXPECT_GE(ten_seconds, 10.0);
  EXPECT_LE(ten_seconds, 10.0 + LatenessStats::BinWidth(10.0) + kEdgeRounding);
}

TEST(LatenessStatsTest, SummaryIsOneLine) {
  LatenessStats stats;
  const double period = 2e-3;
  for (int i = 0; i < 2600; ++i) stats.Record(11.5e-6, period);  // p50: bin [11, 12) us
  for (int i = 0; i < 2448; ++i) stats.Record(50.5e-6, period);
  for (int i = 0; i < 51; ++i) stats.Record(84.5e-6, period);    // p99 = rank 5049
  stats.Record(1.2e-3, period);
  EXPECT_EQ(stats.Summary(),
            "steps timed 5100, lateness p50 12 us, p99 85 us, max 1.2 ms, overruns 0");
  stats.Record(2.5, period);
  EXPECT_EQ(stats.Summary(),
            "steps timed 5101, lateness p50 12 us, p99 85 us, max 2.5 s, overruns 1");
}

}  // namespace
}  // namespace dlc
