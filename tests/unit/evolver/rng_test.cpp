// The evolver's random streams: fixed by (seed, generation, index), and the normals are
// standard normal (both values of each Box-Muller pair are used).
#include "evolver/rng.h"
#include "evolver/rng_lanes.h"

#include <gtest/gtest.h>

#include <cmath>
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

#ifdef EVOLOCO_RNG_LANES
// Eight streams side by side (the mutation's, evolver/rng_lanes.h) give each stream's
// normal_zig numbers, also when the draws made ahead run out (spare 0 and 1: every wedge or
// tail then continues the stream itself) and when lanes are set again for the next genomes.
TEST(Rng, EightStreamsGiveEachStreamsZigguratNormals) {
  const ZigguratTables& t = ZigguratTables::get();
  for (int spare : {0, 1, 32}) {
    RngLanes8 lanes(spare);
    for (int round = 0; round < 3; ++round) {
      const int n = 50 + 200 * round;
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
