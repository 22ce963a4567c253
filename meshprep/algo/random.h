// panoprep's seeded random numbers: the same sequence on every machine,
// compiler and standard library (std::uniform_*_distribution is not).
// Xorshift64 draws the library's samples (walk viewpoints of culling and
// of the silhouette metrics) and the tests'; SplitMix64 builds the sample
// environment, which it defines.
#pragma once

#include <cstdint>

namespace meshprep {

/// The golden-ratio increment: spreads small seeds over the state space.
inline constexpr std::uint64_t kSeedSpread = 0x9E3779B97F4A7C15ull;

/// The state for stream `salt` of `seed` (never 0 for salt odd).
constexpr std::uint64_t seed_state(std::uint64_t seed, std::uint64_t salt) { return seed * kSeedSpread + salt; }

/// Marsaglia's xorshift64 (13, 7, 17). The state must not be 0.
class Xorshift64 {
 public:
  explicit constexpr Xorshift64(std::uint64_t state) : s_(state) {}
  constexpr std::uint64_t next() {
    s_ ^= s_ << 13, s_ ^= s_ >> 7, s_ ^= s_ << 17;
    return s_;
  }
  /// In [0, 1), from the top 53 bits.
  constexpr double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
  constexpr double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// In [0, n), from the top 53 bits; 0 when n is 0.
  constexpr std::uint64_t below(std::uint64_t n) { return n ? (next() >> 11) % n : 0; }
  constexpr std::uint64_t state() const { return s_; }

 private:
  std::uint64_t s_;
};

/// Vigna's splitmix64: any state, including 0.
class SplitMix64 {
 public:
  explicit constexpr SplitMix64(std::uint64_t seed) : s_(seed) {}
  constexpr std::uint64_t next() {
    std::uint64_t z = (s_ += kSeedSpread);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// In [0, 1), from the top 53 bits.
  constexpr double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
  constexpr double uniform(double a, double b) { return a + (b - a) * uniform(); }

 private:
  std::uint64_t s_;
};

}  // namespace meshprep
