#pragma once
// A small, portable random generator (xoshiro256**, seeded by SplitMix64) with our own
// uniform and normal draws, so a seed gives the same numbers on every platform and library.
// Streams are derived from (seed, generation, index): each individual of a batch has its own.
#include <cmath>
#include <cstdint>
#include <numbers>

namespace evoloco {

inline uint64_t splitmix64(uint64_t& x) {
  uint64_t z = (x += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

class Rng {
 public:
  explicit Rng(uint64_t seed) {
    for (auto& s : s_) s = splitmix64(seed);
  }
  // The stream of one individual of one generation.
  static Rng stream(uint64_t seed, uint64_t generation, uint64_t index) {
    uint64_t x = seed;
    uint64_t a = splitmix64(x) ^ (generation * 0xd1b54a32d192ed03ull);
    uint64_t b = splitmix64(a) ^ (index * 0x8cb92ba72f3d8dd7ull);
    return Rng(splitmix64(b));
  }

  uint64_t next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // [0, n)
  uint64_t below(uint64_t n) {
    return static_cast<uint64_t>(uniform() * static_cast<double>(n)) % n;
  }
  // Standard normal (Box-Muller). Both values of a pair are used: the mutation draws one
  // normal per parameter, and log/cos/sin were as costly as the batched episodes.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace evoloco
