#pragma once
// A small, portable random generator (xoshiro256**, seeded by SplitMix64) with our own
// uniform and normal draws, so a seed gives the same numbers on every platform and library.
// Streams are derived from (seed, generation, index): each individual of a batch has its own.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace evoloco {

/// Ziggurat tables (Doornik 2005, "An improved ziggurat method to generate normal random
/// samples"; 128 blocks, R = 3.442619855899, V = 9.91256303526217e-3). x[i]: the right edge of
/// block i; ratio[i] = x[i + 1] / x[i].
struct ZigguratTables {
  static constexpr int kBlocks = 128;
  static constexpr double kR = 3.442619855899;
  static constexpr double kV = 9.91256303526217e-3;
  std::array<double, kBlocks + 1> x{};
  std::array<double, kBlocks> ratio{};
  /// The wedge test without exp for most draws. A wedge draw at |x| in block i (1 ..
  /// kBlocks - 1, |x| in [a, b] = [x[i + 1], x[i]]) is accepted iff its uniform U exceeds
  /// g(|x|) = (e^(-a^2/2) - e^(-x^2/2)) / (e^(-a^2/2) - e^(-b^2/2)), which rises with |x|;
  /// wedge_g[i][k] is g at a + k (b - a) / kWedgeSteps, so a U above the next point or below
  /// this one decides the draw as the exact test would (docs/evolver.md, "The mutation's
  /// normals"). Why: the two exp of the exact test were a quarter of the mutation's normals.
  static constexpr int kWedgeSteps = 32;
  std::array<std::array<double, kWedgeSteps + 1>, kBlocks> wedge_g{};
  std::array<double, kBlocks> wedge_steps_per_x{};  ///< kWedgeSteps / (b - a)
  ZigguratTables() {
    double f = std::exp(-0.5 * kR * kR);
    x[0] = kV / f;  ///< the bottom block (with the tail) as a box of the same area
    x[1] = kR;
    x[kBlocks] = 0;
    for (int i = 2; i < kBlocks; ++i) {
      x[i] = std::sqrt(-2 * std::log(kV / x[i - 1] + f));
      f = std::exp(-0.5 * x[i] * x[i]);
    }
    for (int i = 0; i < kBlocks; ++i) ratio[i] = x[i + 1] / x[i];
    for (int i = 1; i < kBlocks; ++i) {
      const long double a = x[i + 1], b = x[i];
      const long double fa = std::exp(-0.5L * a * a), d = fa - std::exp(-0.5L * b * b);
      for (int k = 0; k <= kWedgeSteps; ++k) {
        const long double s = a + (b - a) * k / kWedgeSteps;
        wedge_g[i][k] = static_cast<double>((fa - std::exp(-0.5L * s * s)) / d);
      }
      wedge_steps_per_x[i] = static_cast<double>(kWedgeSteps / (b - a));
    }
  }
  static const ZigguratTables& get() {
    static const ZigguratTables t;
    return t;
  }
};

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
  /// The stream of one individual of one generation.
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
  /// [0, 1) with 53 random bits.
  double uniform() { return uniform_of(next()); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// [0, n): floor(u n), and 0 in the rare case that u n rounds up to n (what % n gave, without
  /// a 64-bit division per parent drawn).
  uint64_t below(uint64_t n) {
    const auto r = static_cast<uint64_t>(uniform() * static_cast<double>(n));
    return r < n ? r : 0;
  }
  /// Standard normal (Box-Muller). Both values of a pair are used: the mutation draws one
  /// normal per parameter, and log/cos/sin were as costly as the batched episodes.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  ///< (0, 1]
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }
  /// Standard normal by the ziggurat (exact; one 64-bit draw and a table compare for 97.2% of
  /// the draws, two exp in the wedges (block 127, whose ratio is 0, always: 0.8% of the draws)
  /// and log in the tail; measured 2.8% of the draws leave the fast path): about 15x cheaper than
  /// normal(), which made make_batch cost a fifth of the evolver's time. The mutation uses it.
  double normal_zig() { return normal_zig(ZigguratTables::get()); }
  /// The same with the tables passed in (the mutation's loop: no static guard per draw).
  double normal_zig(const ZigguratTables& t) { return zig_normal(t, *this); }
  /// The generator's state (xoshiro256**), to run streams side by side (evolver/rng_lanes.h).
  std::array<uint64_t, 4> state() const { return {s_[0], s_[1], s_[2], s_[3]}; }
  static Rng from_state(const std::array<uint64_t, 4>& s) {
    Rng r(0);
    for (int k = 0; k < 4; ++k) r.s_[k] = s[k];
    return r;
  }

  /// The ziggurat on any source of a stream's 64-bit draws (`uint64_t next()`): this Rng, or
  /// draws of it made ahead in a buffer (evolver/rng_lanes.h). One code for both, so both give
  /// the same numbers.
  template <class Source>
  static double zig_normal(const ZigguratTables& t, Source& src) {
    for (;;) {
      const uint64_t bits = src.next();
      const double u = zig_u(bits);
      const int i = zig_block(bits);
      if (std::fabs(u) < t.ratio[i]) return u * t.x[i];
      double x;
      if (zig_rest(t, bits, src, x)) return x;
    }
  }
  /// The parts of a ziggurat draw from its 64 bits: u in [-1, 1) and the block (low 7 bits).
  static double zig_u(uint64_t bits) {
    return 2.0 * (static_cast<double>(bits >> 11) * 0x1.0p-53) - 1.0;
  }
  static int zig_block(uint64_t bits) { return static_cast<int>(bits & 0x7f); }
  /// [0, 1) from a draw's 53 high bits (uniform(), and the wedge's uniform).
  static double uniform_of(uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }
  /// The rest of a ziggurat draw whose `bits` failed the fast test (|u| >= ratio[i]): the tail
  /// or the wedge, drawing from src; false when the wedge rejects (draw again).
  template <class Source>
  static bool zig_rest(const ZigguratTables& t, uint64_t bits, Source& src, double& out) {
    const double u = zig_u(bits);
    const int i = zig_block(bits);
    if (i == 0) {
      out = zig_tail(src, u < 0);
      return true;
    }
    const double x = u * t.x[i];
    if (wedge_accepts(t, i, x, uniform_of(src.next()))) {
      out = x;
      return true;
    }
    return false;
  }
  /// The wedge test of block i (1 .. kBlocks - 1) for the draw x and its uniform U in [0, 1):
  /// decided by the tabulated bounds of ZigguratTables::wedge_g when U is clear of them by
  /// kWedgeMargin, else by wedge_accepts_exact. Always the result of wedge_accepts_exact: the
  /// exact test's rounding (a few ulp of f1 <= 2.1) moves its threshold on U by less than
  /// 1e-12 (its slope in U, f1 - f0, is at least 0.016 in every block), far inside the margin.
  /// Test: Rng.WedgeBoundsDecideAsTheExactTest.
  static bool wedge_accepts(const ZigguratTables& t, int i, double x, double U) {
    constexpr double kWedgeMargin = 1e-9;
    const double s = std::fabs(x);
    const int k = std::clamp(static_cast<int>((s - t.x[i + 1]) * t.wedge_steps_per_x[i]), 0,
                             ZigguratTables::kWedgeSteps - 1);
    if (U > t.wedge_g[i][k + 1] + kWedgeMargin) return true;
    if (U < t.wedge_g[i][k] - kWedgeMargin) return false;
    return wedge_accepts_exact(t, i, x, U);
  }
  /// The wedge test as first written (Doornik): a point uniform in height between the
  /// density at the block's two edges, relative to the density at x, lies under it.
  static bool wedge_accepts_exact(const ZigguratTables& t, int i, double x, double U) {
    const double f0 = std::exp(-0.5 * (t.x[i] * t.x[i] - x * x));
    const double f1 = std::exp(-0.5 * (t.x[i + 1] * t.x[i + 1] - x * x));
    return f1 + U * (f0 - f1) < 1.0;
  }

 private:
  template <class Source>
  static double zig_tail(Source& src, bool negative) {
    double x, y;
    do {
      x = std::log(1.0 - uniform_of(src.next())) / ZigguratTables::kR;  ///< 1 - u is in (0, 1]
      y = std::log(1.0 - uniform_of(src.next()));
    } while (-2 * y < x * x);
    return negative ? x - ZigguratTables::kR : ZigguratTables::kR - x;
  }
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace evoloco
