// The plant's counter-based random numbers (dlc/plants/plant_noise.h) against independent
// truth: SplitMix64's published first output, values pinned from the Python transcription of
// the documented generator (scripts/plant_noise_reference.py), and the statistics of a standard
// normal within bounds that follow from the sample size.

#include "dlc/plants/plant_noise.h"

#include <cmath>
#include <cstdint>
#include <set>

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace dlc {
namespace {

TEST(PlantNoiseTest, SplitMix64IsTheReferenceGenerator) {
  // The first output of Vigna's splitmix64.c seeded with 0 (its state advances by the golden
  // gamma before the output function, as SplitMix64 here does).
  EXPECT_EQ(SplitMix64(0), 0xE220A8397B1DCDAFULL);
}

TEST(PlantNoiseTest, ValuesAreThoseOfThePythonTranscription) {
  // python3 scripts/plant_noise_reference.py prints these (float.hex()).
  struct Pinned {
    std::uint64_t seed;
    NoiseStream stream;
    int rep, sample, axis;
    double value;
  };
  const Pinned pinned[] = {
      {0, NoiseStream::kMeasurement, 1, 0, 0, -0x1.2e202db4f66b0p-1},
      {7, NoiseStream::kMeasurement, 1, 0, 1, -0x1.aaee6b29a8425p+0},
      {7, NoiseStream::kDisturbance, 3, 25, 0, -0x1.e2f8f573af843p+0},
      {123456789, NoiseStream::kMeasurement, 300, 49, 1, 0x1.76700dd84ec50p-2},
      {9007199254740992ULL, NoiseStream::kDisturbance, 1, 0, 5, 0x1.8e9e47e4b1c04p-1},
  };
  for (const Pinned& p : pinned) {
    EXPECT_EQ(test::Bits(StandardNormal(p.seed, p.stream, p.rep, p.sample, p.axis)),
              test::Bits(p.value))
        << "seed " << p.seed << " rep " << p.rep << " sample " << p.sample << " axis " << p.axis;
  }
}

TEST(PlantNoiseTest, SameKeySameBitsOtherKeysOtherNumbers) {
  const double once = StandardNormal(42, NoiseStream::kMeasurement, 5, 17, 1);
  EXPECT_EQ(test::Bits(once), test::Bits(StandardNormal(42, NoiseStream::kMeasurement, 5, 17, 1)));
  // Changing any one part of the key gives another number.
  std::set<std::uint64_t> seen = {test::Bits(once)};
  seen.insert(test::Bits(StandardNormal(43, NoiseStream::kMeasurement, 5, 17, 1)));
  seen.insert(test::Bits(StandardNormal(42, NoiseStream::kDisturbance, 5, 17, 1)));
  seen.insert(test::Bits(StandardNormal(42, NoiseStream::kMeasurement, 6, 17, 1)));
  seen.insert(test::Bits(StandardNormal(42, NoiseStream::kMeasurement, 5, 18, 1)));
  seen.insert(test::Bits(StandardNormal(42, NoiseStream::kMeasurement, 5, 17, 0)));
  EXPECT_EQ(seen.size(), 6u);
}

// Mean, variance, the fraction beyond one standard deviation and the correlation of
// neighbouring samples over n draws, each within 5 of its own standard errors (a false alarm
// about once in 3.5 million runs; the draws are fixed, so the test is deterministic).
void ExpectStandardNormal(std::uint64_t seed, NoiseStream stream) {
  const int reps = 200, samples = 250, axes = 4;
  const double n = static_cast<double>(reps) * samples * axes;
  double sum = 0.0, sum2 = 0.0, beyond = 0.0, lag = 0.0;
  for (int rep = 1; rep <= reps; ++rep) {
    for (int axis = 0; axis < axes; ++axis) {
      double previous = StandardNormal(seed, stream, rep, 0, axis);
      for (int k = 0; k < samples; ++k) {
        const double z = StandardNormal(seed, stream, rep, k, axis);
        sum += z;
        sum2 += z * z;
        beyond += std::abs(z) > 1.0 ? 1.0 : 0.0;
        if (k > 0) lag += z * previous;
        previous = z;
      }
    }
  }
  const double mean = sum / n, variance = sum2 / n - mean * mean;
  EXPECT_LT(std::abs(mean), 5.0 / std::sqrt(n));                  // se of the mean: 1/√n
  EXPECT_LT(std::abs(variance - 1.0), 5.0 * std::sqrt(2.0 / n));  // se of s²: √(2/n)
  const double p = 0.31731050786291415;                           // P(|z| > 1) = erfc(1/√2)
  EXPECT_LT(std::abs(beyond / n - p), 5.0 * std::sqrt(p * (1 - p) / n));
  const double pairs = static_cast<double>(reps) * (samples - 1) * axes;
  EXPECT_LT(std::abs(lag / pairs), 5.0 / std::sqrt(pairs));  // independent samples
}

TEST(PlantNoiseTest, DrawsAreStandardNormal) {
  ExpectStandardNormal(0, NoiseStream::kMeasurement);
  ExpectStandardNormal(20261221, NoiseStream::kDisturbance);
}

}  // namespace
}  // namespace dlc
