/**
 * @file rng.h
 * @brief Seeded, platform-independent random numbers for reproducible runs.
 *
 * std::uniform_real_distribution is implementation-defined, so the same seed could give different
 * age sequences on different standard libraries. Everything that draws randomness in ncs uses this
 * generator (xoshiro256** seeded by SplitMix64) and its own conversions instead.
 */
#pragma once

#include <cstdint>

namespace ncs {

/// SplitMix64 step: used for seeding and as a stateless hash of (seed, index).
inline uint64_t splitMix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// xoshiro256** generator with a uniform double in [0, 1).
class Rng {
 public:
  explicit Rng(uint64_t seed) {
    uint64_t s = seed;
    for (auto& word : state_) word = splitMix64(s);
  }

  uint64_t next() {
    const uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t state_[4];
};

/// A generator for draw number @p index of stream @p seed, independent of call order.
inline Rng rngFor(uint64_t seed, uint64_t index) {
  uint64_t s = seed ^ (0xD1B54A32D192ED03ULL * (index + 1));
  return Rng(splitMix64(s));
}

}  // namespace ncs
