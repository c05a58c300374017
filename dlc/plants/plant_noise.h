#pragma once

#include <cstdint>

namespace dlc {

/// The random numbers of a plant's noise and disturbances (PlantImperfections), counter-based:
/// each one is a function of (seed, stream, repetition, sample, axis) alone, with no generator
/// state, so that a plant process killed and restarted, or a repetition run again from step 0,
/// draws exactly the same numbers, and one process and many give the same bytes.
///
/// The exact generator (docs/cli.md, "Noise, loads and saturation", reproduces it in Python):
///   mix(z):   z += 0x9E3779B97F4A7C15; z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9;
///             z = (z ^ (z >> 27)) * 0x94D049BB133111EB; return z ^ (z >> 31)
///             (SplitMix64's output function; all arithmetic modulo 2^64)
///   h       = mix(mix(mix(mix(mix(seed) ^ stream) ^ repetition) ^ sample) ^ axis)
///   U1      = ((mix(h ^ 1) >> 11) + 1) / 2^53     in (0, 1]
///   U2      =  (mix(h ^ 2) >> 11)      / 2^53     in [0, 1)
///   z       = sqrt(-2 ln U1) cos(2π U2)           (Box-Muller, one of the pair)
/// with ln, sqrt and cos those of the C library (glibc's: correctly rounded sqrt, log and cos
/// within 1 ulp), so the same build gives the same bits everywhere; repetition, sample and
/// axis enter as unsigned 64-bit integers (repetition from 1, sample k and axis from 0).
enum class NoiseStream : std::uint64_t {
  kMeasurement = 0,  ///< plant.noise.output_std: the noise of the measurement y(k)
  kDisturbance = 1,  ///< plant.noise.disturbance_std: the disturbance added to u(k)
};

/// SplitMix64's output function (mix above).
std::uint64_t SplitMix64(std::uint64_t z);

/// The standard normal number z of (seed, stream, repetition, sample, axis), as above.
/// Preconditions: repetition >= 0, sample >= 0, axis >= 0.
double StandardNormal(std::uint64_t seed, NoiseStream stream, int repetition, int sample,
                      int axis);

}  // namespace dlc
