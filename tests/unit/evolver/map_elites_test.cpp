// MAP-Elites: insertion, collisions inside one batch, random infill, variation within bounds.
#include "evolver/map_elites.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "evolver/rng.h"
#include "evolver/worker_pool.h"

namespace evoloco {
namespace {

Evaluation eval(int cell, double fitness, bool valid = true) {
  Evaluation e;
  e.valid = valid;
  e.fitness = fitness;
  e.cell = cell;
  e.final_x = fitness;
  e.steps = 10;
  return e;
}

TEST(MapElites, InsertsIntoEmptyCellsAndKeepsTheBetter) {
  MapElitesSettings s;
  s.num_cells = 4;
  MapElites me(s, 2);
  std::vector<float> g{1, 1, 2, 2, 3, 3};
  std::vector<Evaluation> e{eval(0, 1.0), eval(1, 5.0), eval(0, 0.5)};
  EXPECT_EQ(me.insert(g, e), 2);
  EXPECT_EQ(me.coverage(), 2);
  EXPECT_EQ(me.cells()[0].params, (std::vector<float>{1, 1}));  // 0.5 < 1.0: not replaced
  std::vector<float> g2{9, 9};
  std::vector<Evaluation> e2{eval(0, 2.0)};
  EXPECT_EQ(me.insert(g2, e2), 1);
  EXPECT_EQ(me.cells()[0].params, (std::vector<float>{9, 9}));
  EXPECT_DOUBLE_EQ(me.cells()[0].fitness, 2.0);
  // An equal fitness does not replace the elite.
  std::vector<float> g3{7, 7};
  std::vector<Evaluation> e3{eval(0, 2.0)};
  EXPECT_EQ(me.insert(g3, e3), 0);
  EXPECT_EQ(me.cells()[0].params, (std::vector<float>{9, 9}));
}

TEST(MapElites, BetterOfTwoOffspringInOneCellWinsWhateverTheOrder) {
  MapElitesSettings s;
  s.num_cells = 3;
  for (int order = 0; order < 2; ++order) {
    MapElites me(s, 1);
    std::vector<float> g = order ? std::vector<float>{2, 1} : std::vector<float>{1, 2};
    std::vector<Evaluation> e = order ? std::vector<Evaluation>{eval(2, 3.0), eval(2, 1.0)}
                                      : std::vector<Evaluation>{eval(2, 1.0), eval(2, 3.0)};
    me.insert(g, e);
    EXPECT_EQ(me.cells()[2].params[0], 2.0f) << "order " << order;
    EXPECT_DOUBLE_EQ(me.cells()[2].fitness, 3.0);
  }
}

TEST(MapElites, InvalidEvaluationsStayOut) {
  MapElitesSettings s;
  s.num_cells = 2;
  MapElites me(s, 1);
  std::vector<float> g{1, 2};
  std::vector<Evaluation> e{eval(0, 100.0, false), eval(1, std::nan(""))};
  EXPECT_EQ(me.insert(g, e), 0);
  EXPECT_EQ(me.coverage(), 0);
}

TEST(MapElites, ScoresOverFilledCells) {
  MapElitesSettings s;
  s.num_cells = 4;
  s.fitness_offset = -10;
  MapElites me(s, 1);
  std::vector<float> g{0, 0, 0};
  std::vector<Evaluation> e{eval(0, 1.0), eval(1, -4.0), eval(3, -20.0)};
  e[0].final_x = 3;
  e[0].final_y = 4;
  e[1].final_x = 1;
  e[2].final_x = 2;
  me.insert(g, e);
  EXPECT_DOUBLE_EQ(me.qd_score(), 11.0 + 6.0 + 0.0);
  EXPECT_DOUBLE_EQ(me.best_fitness(), 1.0);
  EXPECT_DOUBLE_EQ(me.best_distance(), 5.0);
  EXPECT_DOUBLE_EQ(me.median_distance(), 2.0);
}

TEST(MapElites, RandomInfillThenIsoLineDdWithinBounds) {
  MapElitesSettings s;
  s.num_cells = 10;
  s.batch = 64;
  s.random_fraction = 0.2;  // random until 2 cells are filled
  s.sigma_iso = 0.5;        // large, so clamping is exercised
  s.sigma_line = 2.0;
  s.lo = -1;
  s.hi = 1;
  s.init_lo = -0.1f;
  s.init_hi = 0.1f;
  const int P = 30;
  MapElites me(s, P);
  std::vector<float> g;
  me.make_batch(5, 0, g);
  ASSERT_EQ(g.size(), 64u * P);
  for (float v : g) {
    EXPECT_GE(v, -0.1f);
    EXPECT_LE(v, 0.1f);
  }
  std::vector<float> again;
  me.make_batch(5, 0, again);
  EXPECT_EQ(g, again);  // same seed and generation: same batch
  me.make_batch(6, 0, again);
  EXPECT_NE(g, again);
  // One filled cell (< 2): still random.
  std::vector<Evaluation> e(64, eval(0, -100.0, false));
  e[0] = eval(3, 1.0);
  me.insert(g, e);
  me.make_batch(5, 1, again);
  for (float v : again) EXPECT_LE(std::abs(v), 0.1f);
  // Two filled cells with parameters at the bounds: variation, clamped to [lo, hi].
  std::vector<float> parents(2 * P);
  for (int k = 0; k < P; ++k) {
    parents[k] = 1.0f;
    parents[P + k] = -1.0f;
  }
  std::vector<Evaluation> pe{eval(1, 1.0), eval(7, 1.0)};
  me.insert(parents, pe);
  me.make_batch(5, 2, again);
  bool outside_init = false, at_bound = false;
  for (float v : again) {
    EXPECT_GE(v, -1.0f);
    EXPECT_LE(v, 1.0f);
    outside_init |= std::abs(v) > 0.1f;
    at_bound |= std::abs(v) == 1.0f;
  }
  EXPECT_TRUE(outside_init);
  EXPECT_TRUE(at_bound);
}

// The batch is the same when it is made on several threads (each genome has its own stream).
TEST(MapElites, BatchMadeOnAPoolIsTheBatchMadeAlone) {
  MapElitesSettings s;
  s.num_cells = 10;
  s.batch = 37;  // not a multiple of the thread count
  const int P = 11;
  MapElites me(s, P);
  std::vector<float> parents(3 * P);
  for (int k = 0; k < 3 * P; ++k) parents[k] = 0.01f * static_cast<float>(k % 17) - 0.05f;
  std::vector<Evaluation> pe{eval(1, 1.0), eval(4, 1.0), eval(8, 1.0)};
  me.insert(parents, pe);
  for (int workers : {1, 2, 3}) {
    WorkerPool pool(workers);
    for (int64_t generation : {0, 1, 9}) {
      std::vector<float> alone, pooled;
      me.make_batch(3, generation, alone);
      me.make_batch(3, generation, pooled, &pool);
      EXPECT_EQ(alone, pooled) << workers << " workers, generation " << generation;
    }
  }
}

// make_genomes draws the normals of eight genomes side by side (evolver/rng_lanes.h on AVX-512
// machines): the genomes must be exactly those of the rule in map_elites.h, written here with
// one scalar stream per genome. Enough draws that the ziggurat's wedges and tail (the scalar
// fallback of a lane) occur many times; odd counts and offsets leave spare lanes.
TEST(MapElites, EightStreamBatchIsTheScalarBatch) {
  MapElitesSettings s;
  s.num_cells = 10;
  s.batch = 45;
  s.sigma_iso = 0.3;  // large, so clamping is exercised too
  const ZigguratTables& zig = ZigguratTables::get();
  for (int P : {207, 11, 1}) {
    MapElites me(s, P);
    std::vector<float> parents(3 * P);
    for (int k = 0; k < 3 * P; ++k) parents[k] = 0.013f * static_cast<float>(k % 23) - 0.15f;
    std::vector<Evaluation> pe{eval(1, 1.0), eval(4, 1.0), eval(8, 1.0)};
    me.insert(parents, pe);
    const int filled[] = {1, 4, 8};
    int64_t slow = 0;  // draws that failed the ziggurat's fast test
    for (int64_t generation = 0; generation < 30; ++generation) {
      for (auto [first, count] : {std::pair{0, 45}, std::pair{3, 29}, std::pair{44, 1}}) {
        std::vector<float> got;
        me.make_genomes(9, generation, first, count, got);
        ASSERT_EQ(got.size(), static_cast<size_t>(count * P));
        for (int k = 0; k < count; ++k) {
          Rng rng =
              Rng::stream(9, static_cast<uint64_t>(generation), static_cast<uint64_t>(first + k));
          const float* x = me.cells()[filled[rng.below(3)]].params.data();
          const float* y = me.cells()[filled[rng.below(3)]].params.data();
          const double line = s.sigma_line * rng.normal_zig(zig);
          for (int j = 0; j < P; ++j) {
            Rng peek = rng;
            const uint64_t bits = peek.next();
            slow += std::fabs(Rng::zig_u(bits)) < zig.ratio[Rng::zig_block(bits)] ? 0 : 1;
            const double v = x[j] + s.sigma_iso * rng.normal_zig(zig) + line * (y[j] - x[j]);
            const float want = std::clamp(static_cast<float>(v), s.lo, s.hi);
            ASSERT_EQ(got[static_cast<size_t>(k * P + j)], want)
                << "P " << P << ", generation " << generation << ", genome " << first + k
                << ", parameter " << j;
          }
        }
      }
    }
    if (P == 207) {
      EXPECT_GT(slow, 1000);  // 30 x 75 genomes x 207 draws: ~1.2% of 466 k
    }
  }
}

TEST(MapElites, ArchiveMessageRoundTrip) {
  MapElitesSettings s;
  s.num_cells = 5;
  MapElites me(s, 3);
  std::vector<float> g{0.25f, -0.5f, 1.0f};
  std::vector<Evaluation> e{eval(4, 2.5)};
  e[0].heading = 3.0;
  e[0].final_yaw = -0.2;
  me.insert(g, e);
  ArchiveInfo info;
  info.gait = "trot";
  info.num_inputs = 0;  // shape is the caller's; 3 = H(I+1) + O(H+1) with I=0, H=1, O=1
  info.num_hidden = 1;
  info.num_outputs = 1;
  const archive_t a = to_archive(me, info, 1, 2);
  EXPECT_EQ(a.num_cells, 5);
  EXPECT_TRUE(a.cells[4].filled);
  EXPECT_FALSE(a.cells[0].filled);
  EXPECT_EQ(a.cells[0].num_params, 0);
  MapElites back(s, 3);
  from_archive(back, a);
  EXPECT_EQ(back.cells()[4].params, g);
  EXPECT_DOUBLE_EQ(back.cells()[4].fitness, 2.5);
  EXPECT_DOUBLE_EQ(back.cells()[4].heading, 3.0);
  EXPECT_EQ(back.coverage(), 1);
}

}  // namespace
}  // namespace evoloco
