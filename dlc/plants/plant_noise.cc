#include "dlc/plants/plant_noise.h"

#include <cmath>

namespace dlc {

std::uint64_t SplitMix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double StandardNormal(std::uint64_t seed, NoiseStream stream, int repetition, int sample,
                      int axis) {
  std::uint64_t h = SplitMix64(seed);
  h = SplitMix64(h ^ static_cast<std::uint64_t>(stream));
  h = SplitMix64(h ^ static_cast<std::uint64_t>(repetition));
  h = SplitMix64(h ^ static_cast<std::uint64_t>(sample));
  h = SplitMix64(h ^ static_cast<std::uint64_t>(axis));
  constexpr double kTwoToMinus53 = 1.0 / 9007199254740992.0;
  const double u1 = static_cast<double>((SplitMix64(h ^ 1) >> 11) + 1) * kTwoToMinus53;
  const double u2 = static_cast<double>(SplitMix64(h ^ 2) >> 11) * kTwoToMinus53;
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

}  // namespace dlc
