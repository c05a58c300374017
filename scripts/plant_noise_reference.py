#!/usr/bin/env python3
"""The plant's noise generator (dlc/plants/plant_noise.h) transcribed from its documentation, as
an outsider would: every random number of plant.noise is a function of (seed, stream,
repetition, sample, axis) alone. Prints the values tests/plants/plant_noise_test.cc pins.

    python3 scripts/plant_noise_reference.py            # the pinned values
    python3 scripts/plant_noise_reference.py SEED STREAM REP SAMPLE AXIS   # one number

stream 0 is the measurement noise (plant.noise.output_std), 1 the input disturbance
(plant.noise.disturbance_std); the noise added is the axis's std times this number."""
import math
import sys

MASK = (1 << 64) - 1


def mix(z):
    """SplitMix64's output function, modulo 2^64."""
    z = (z + 0x9E3779B97F4A7C15) & MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


def standard_normal(seed, stream, rep, sample, axis):
    h = mix(seed)
    for part in (stream, rep, sample, axis):
        h = mix(h ^ part)
    u1 = ((mix(h ^ 1) >> 11) + 1) / 2.0**53  # (0, 1]
    u2 = (mix(h ^ 2) >> 11) / 2.0**53  # [0, 1)
    return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)


if __name__ == "__main__":
    if len(sys.argv) == 6:
        print(repr(standard_normal(*(int(a) for a in sys.argv[1:]))))
        sys.exit(0)
    print("SplitMix64(0) =", hex(mix(0)))
    for key in [(0, 0, 1, 0, 0), (7, 0, 1, 0, 1), (7, 1, 3, 25, 0), (123456789, 0, 300, 49, 1),
                (2**53, 1, 1, 0, 5)]:
        value = standard_normal(*key)
        print(key, repr(value), value.hex())
