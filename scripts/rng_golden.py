#!/usr/bin/env python3
"""Golden values of clfnav's random engine, from an independent implementation.

clfnav::Rng is xoshiro256** (Blackman & Vigna, "Scrambled linear pseudorandom
number generators", 2021, reference code at prng.di.unimi.it) whose four state
words are the first four outputs of SplitMix64 (Steele, Lea & Flood 2014)
started at the seed. This script implements both algorithms from those
descriptions, in Python's arbitrary-precision integers masked to 64 bits, and
prints the values that tests/core/random_test.cpp pins:

    python3 scripts/rng_golden.py

(outputs 1-8 and 1000 for the seeds 0 and 20261216).
"""

MASK = (1 << 64) - 1


def splitmix64_stream(seed):
    state = seed & MASK
    while True:
        state = (state + 0x9E3779B97F4A7C15) & MASK
        z = state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        yield z ^ (z >> 31)


def rotl(x, k):
    return ((x << k) | (x >> (64 - k))) & MASK


def xoshiro256starstar(seed):
    sm = splitmix64_stream(seed)
    s = [next(sm) for _ in range(4)]
    while True:
        result = (rotl((s[1] * 5) & MASK, 7) * 9) & MASK
        t = (s[1] << 17) & MASK
        s[2] ^= s[0]
        s[3] ^= s[1]
        s[1] ^= s[2]
        s[0] ^= s[3]
        s[2] ^= t
        s[3] = rotl(s[3], 45)
        yield result


def main():
    for seed in (0, 20261216):
        gen = xoshiro256starstar(seed)
        values = [next(gen) for _ in range(1000)]
        print(f"seed {seed}:")
        for i in range(8):
            print(f"  output {i + 1}: 0x{values[i]:016X}ULL")
        print(f"  output 1000: 0x{values[999]:016X}ULL")


if __name__ == "__main__":
    main()
