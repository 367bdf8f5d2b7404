// The evolver's random streams: fixed by (seed, generation, index), and the normals are
// standard normal (both values of each Box-Muller pair are used).
#include "evolver/rng.h"
#include "evolver/rng_lanes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace evoloco {
namespace {

TEST(Rng, AStreamIsFixedByItsSeedGenerationAndIndex) {
  Rng a = Rng::stream(1, 2, 3), b = Rng::stream(1, 2, 3), c = Rng::stream(1, 2, 4);
  int same_as_other_index = 0;
  for (int k = 0; k < 1000; ++k) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    same_as_other_index += x == c.normal() ? 1 : 0;
  }
  EXPECT_EQ(same_as_other_index, 0);
}

TEST(Rng, NormalsHaveMeanZeroVarianceOneAndUncorrelatedPairs) {
  Rng r = Rng::stream(7, 0, 0);
  constexpr int kPairs = 200000;
  double sum = 0, sum2 = 0, sum4 = 0, pair = 0;
  for (int k = 0; k < kPairs; ++k) {
    const double x = r.normal(), y = r.normal();
    sum += x + y;
    sum2 += x * x + y * y;
    sum4 += x * x * x * x + y * y * y * y;
    pair += x * y;
  }
  const double n = 2.0 * kPairs;
  // Standard errors: mean 1/sqrt(n) = 0.0016, variance sqrt(2/n) = 0.0022, kurtosis ~0.01.
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.015);
  EXPECT_NEAR(sum4 / n, 3.0, 0.06);
  EXPECT_NEAR(pair / kPairs, 0.0, 0.015);
}

// The ziggurat normals (the mutation's): moments, and the tail beyond the ziggurat's R = 3.44
// (its own code path) at the normal's rate.
TEST(Rng, ZigguratNormalsAreStandardNormal) {
  Rng r = Rng::stream(11, 0, 0);
  constexpr int kN = 400000;
  double sum = 0, sum2 = 0, sum4 = 0;
  int beyond_1 = 0, beyond_r = 0;
  for (int k = 0; k < kN; ++k) {
    const double x = r.normal_zig();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    beyond_1 += std::fabs(x) > 1 ? 1 : 0;
    beyond_r += std::fabs(x) > ZigguratTables::kR ? 1 : 0;
  }
  EXPECT_NEAR(sum / kN, 0.0, 0.01);
  EXPECT_NEAR(sum2 / kN, 1.0, 0.015);
  EXPECT_NEAR(sum4 / kN, 3.0, 0.06);
  EXPECT_NEAR(beyond_1 / double(kN), 0.3173, 0.005);  // P(|X| > 1)
  // P(|X| > 3.4426) = 5.76e-4: 230 expected, sd 15.
  EXPECT_GT(beyond_r, 160);
  EXPECT_LT(beyond_r, 300);
  Rng a = Rng::stream(1, 2, 3), b = Rng::stream(1, 2, 3);
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(a.normal_zig(), b.normal_zig());
}

// The archives' numbers: the ziggurat's draws as they were when the shipped archives were
// evolved (FNV-1a of the bits of 3 x 1,000,000 normal_zig draws, taken before the wedge bounds
// and the two-pass lanes). A change here changes which archive every seed gives.
TEST(Rng, ZigguratNormalsAreTheOnesTheArchivesWereEvolvedWith) {
  uint64_t hash = 0xcbf29ce484222325ull;
  for (uint64_t index = 0; index < 3; ++index) {
    Rng r = Rng::stream(1, 2, index);
    for (int k = 0; k < 1000000; ++k) {
      const double x = r.normal_zig();
      uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      for (int b = 0; b < 8; ++b) {
        hash ^= (bits >> (8 * b)) & 0xff;
        hash *= 0x100000001b3ull;
      }
    }
  }
  EXPECT_EQ(hash, 0x6d962529e45b45fbull);
}

// The wedge test by the tabulated bounds decides every draw as the exact test (two exp) does:
// random draws in every block's wedge, and draws whose uniform lies within 1e-8 and 1e-14 of
// the wedge's threshold (where the bounds must hand over to the exact test).
TEST(Rng, WedgeBoundsDecideAsTheExactTest) {
  const ZigguratTables& t = ZigguratTables::get();
  Rng r = Rng::stream(99, 0, 0);
  int accepted = 0, near = 0;
  for (int k = 0; k < 2000000; ++k) {
    const int i = 1 + static_cast<int>(r.below(ZigguratTables::kBlocks - 1));
    const double mag = t.ratio[i] + (1 - t.ratio[i]) * r.uniform();
    const double x = (r.uniform() < 0.5 ? -mag : mag) * t.x[i];
    double u = r.uniform();
    if (k % 2 == 1) {
      const long double a = t.x[i + 1], b = t.x[i], s = std::fabs(x);
      const long double fa = std::exp(-0.5L * a * a);
      const long double g = (fa - std::exp(-0.5L * s * s)) / (fa - std::exp(-0.5L * b * b));
      u = std::max(0.0, static_cast<double>(g) + (r.uniform() - 0.5) * (k % 4 == 1 ? 1e-8 : 1e-14));
      ++near;
    }
    const bool exact = Rng::wedge_accepts_exact(t, i, x, u);
    ASSERT_EQ(Rng::wedge_accepts(t, i, x, u), exact) << "block " << i << ", x " << x << ", u " << u;
    accepted += exact ? 1 : 0;
  }
  EXPECT_EQ(near, 1000000);
  EXPECT_GT(accepted, 500000);  // both outcomes were tried
  EXPECT_LT(accepted, 1500000);
}

#ifdef EVOLOCO_RNG_LANES
// Eight streams side by side (the mutation's, evolver/rng_lanes.h) give each stream's
// normal_zig numbers, also when the draws made ahead run out (spare 0 and 1: every wedge or
// tail then continues the stream itself; 2,000 draws of the default 16 or of 32 also run out)
// and when lanes are set again for the next genomes.
TEST(Rng, EightStreamsGiveEachStreamsZigguratNormals) {
  const ZigguratTables& t = ZigguratTables::get();
  for (int spare : {0, 1, 16, 32}) {
    RngLanes8 lanes(spare);
    for (int round = 0; round < 40; ++round) {
      // Short and long draws, and ones that end at and around the lanes' 56-draw windows.
      static const int kCounts[] = {50, 250, 450, 1, 7, 55, 56, 57, 207, 2000};
      const int n = kCounts[round % 10];
      std::vector<Rng> scalar;
      for (int l = 0; l < RngLanes8::kLanes; ++l) {
        scalar.push_back(Rng::stream(5, static_cast<uint64_t>(round), static_cast<uint64_t>(l)));
        lanes.set(l, scalar.back());
      }
      std::vector<double> got(static_cast<size_t>(n) * RngLanes8::kLanes);
      lanes.normals(t, n, got.data());
      for (int l = 0; l < RngLanes8::kLanes; ++l) {
        for (int j = 0; j < n; ++j) {
          ASSERT_EQ(got[static_cast<size_t>(l * n + j)], scalar[l].normal_zig(t))
              << "spare " << spare << ", round " << round << ", lane " << l << ", draw " << j;
        }
      }
    }
  }
}
#endif

}  // namespace
}  // namespace evoloco
