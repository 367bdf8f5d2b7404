// The batched (SIMD float) evaluator against the scalar double reference: the same verdicts,
// final positions and fitness within float tolerances (docs/evolver.md, "Batched evaluator"),
// every option of the force mapping and episode rules, results independent of threads, lanes
// and batch order; and the accuracy of its branch-free math.
#include "evolver/batched_evaluator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>

#include "evolver/evolver_run.h"
#include "evolver/scalar_evaluator.h"
#include "evolver/simd_lanes.h"
#include "tests/support/srbd_fixtures.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

using testing::config_setup;
using testing::random_genomes;

std::vector<float> evolved_elites(const SrbdWorld& world, int64_t evals, uint64_t seed) {
  MapElites me(MapElitesSettings{}, world.runner().shape().num_params());
  ScalarEvaluator ev(world, me.settings().num_cells, 2);
  RunOptions o;
  o.seed = seed;
  o.budget_evals = evals;
  EvolverRun(me, ev, o).run();
  std::vector<float> g;
  for (const auto& e : me.cells()) {
    if (e.filled) g.insert(g.end(), e.params.begin(), e.params.end());
  }
  return g;
}

struct Agreement {
  int n = 0, verdict_differs = 0, steps_differ = 0, compared = 0;
  std::vector<double> dpos, dfit;  // over episodes with the same verdict and steps, sorted
  double quantile(const std::vector<double>& v, double q) const {
    return v.empty() ? 0 : v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
  }
  void print(const char* what) const {
    std::printf(
        "%-34s %4d episodes: verdict differs %d, steps differ %d; |dpos| m p50 %.1e p90 %.1e "
        "p99 %.1e max %.1e; |dfitness| p50 %.1e p90 %.1e max %.1e\n",
        what, n, verdict_differs, steps_differ, quantile(dpos, 0.5), quantile(dpos, 0.9),
        quantile(dpos, 0.99), dpos.empty() ? 0 : dpos.back(), quantile(dfit, 0.5),
        quantile(dfit, 0.9), dfit.empty() ? 0 : dfit.back());
  }
};

Agreement compare(const std::vector<Evaluation>& a, const std::vector<Evaluation>& b) {
  Agreement r;
  r.n = static_cast<int>(a.size());
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].valid != b[i].valid) {
      ++r.verdict_differs;
      continue;
    }
    if (a[i].steps != b[i].steps) ++r.steps_differ;
    if (!a[i].valid || a[i].steps != b[i].steps) continue;
    r.dpos.push_back(std::hypot(a[i].final_x - b[i].final_x, a[i].final_y - b[i].final_y));
    r.dfit.push_back(std::abs(a[i].fitness - b[i].fitness));
  }
  std::sort(r.dpos.begin(), r.dpos.end());
  std::sort(r.dfit.begin(), r.dfit.end());
  r.compared = static_cast<int>(r.dpos.size());
  return r;
}

std::vector<Evaluation> run(BatchEvaluator& ev, const std::vector<float>& g) {
  std::vector<Evaluation> out(g.size() / ev.num_params());
  ev.evaluate(g, out);
  return out;
}

// Random policies end within a few hundred steps, before chaos amplifies float rounding: tight.
void expect_close_on_random(const SrbdSetup& setup, const char* what, uint64_t seed,
                            float range = 0.1f, int n = 300) {
  const SrbdWorld world(setup);
  ScalarEvaluator scalar(world, 180, 2);
  BatchedEvaluator batched(world, 180, 2);
  const auto g = random_genomes(n, scalar.num_params(), range, seed);
  const Agreement a = compare(run(scalar, g), run(batched, g));
  a.print(what);
  EXPECT_LE(a.verdict_differs, n / 100) << what;
  EXPECT_LE(a.steps_differ, n / 50) << what;
  EXPECT_LE(a.quantile(a.dpos, 0.99), 1e-3) << what;
  EXPECT_LE(a.quantile(a.dfit, 0.99), 1e-3) << what;
}

TEST(BatchedEvaluator, AgreesWithScalarOnRandomPolicies) {
  expect_close_on_random(config_setup("trot.ini"), "trot random", 1);
  expect_close_on_random(config_setup("jump.ini"), "jump random", 2);
  expect_close_on_random(config_setup("trot.ini"), "trot random, weights +-0.5", 3, 0.5f);
}

// Evolved policies walk (or hop) up to the whole episode, where the dynamics amplify any
// rounding: the tolerance comes from the reference's own spread for a 1-ulp change of the
// weights, printed next to the batched deviation.
void expect_close_on_evolved(const std::string& config, uint64_t seed,
                             void (*modify)(SrbdSetup&) = nullptr, int64_t evals = 6000) {
  SrbdSetup setup = config_setup(config);
  if (modify) modify(setup);
  const SrbdWorld world(setup);
  const auto g = evolved_elites(world, evals, seed);
  ScalarEvaluator scalar(world, 180, 2);
  BatchedEvaluator batched(world, 180, 2);
  const auto ref = run(scalar, g);
  auto nudged = g;
  std::mt19937 rng(7);
  for (auto& x : nudged) x = std::nextafter(x, (rng() & 1) ? 1.0f : -1.0f);
  const Agreement a = compare(ref, run(batched, g));
  const Agreement u = compare(ref, run(scalar, nudged));
  int full = 0;
  for (const auto& e : ref) {
    full += e.valid && e.steps == setup.rules.steps * setup.robust.episodes ? 1 : 0;
  }
  std::printf("%s: %d evolved elites, %d run the whole episode\n", config.c_str(), a.n, full);
  a.print("  batched vs scalar");
  u.print("  scalar, weights +-1 ulp, vs scalar");
  ASSERT_GE(a.n, 100);
  EXPECT_LE(a.verdict_differs, a.n / 50);
  EXPECT_GE(a.compared, a.n / 2);
  // Median within 5 mm and 9 of 10 within 5 cm; fitness likewise within 0.05.
  EXPECT_LE(a.quantile(a.dpos, 0.5), 5e-3);
  EXPECT_LE(a.quantile(a.dpos, 0.9), 5e-2);
  EXPECT_LE(a.quantile(a.dfit, 0.5), 5e-3);
  EXPECT_LE(a.quantile(a.dfit, 0.9), 5e-2);
}

TEST(BatchedEvaluator, AgreesWithScalarOnEvolvedTrot) {
  expect_close_on_evolved("trot.ini", 5);
}

TEST(BatchedEvaluator, AgreesWithScalarOnEvolvedJump) {
  expect_close_on_evolved("jump.ini", 6);
}

// The shipped robust, leg-limited setup on evolved policies (the ensemble of every genome).
TEST(BatchedEvaluator, AgreesWithScalarOnEvolvedRobustTrot) {
  expect_close_on_evolved(
      "trot.ini", 7,
      [](SrbdSetup& s) {
        s.model.legs_from_urdf = true;
        s.robust.episodes = 4;
        s.robust.start_speed = {0, 0.2};
        s.robust.push_force = {0, 80};
        s.robust.mass = {0.9, 1.2};
        s.robust.friction = {0.7, 1.0};
        s.robust.noise_velocity = {0, 0.03};
        s.robust.delay = {0, 1};
      },
      3000);
}

// Every option of the force mapping, the model and the episode rules, each against the
// reference on short episodes.
TEST(BatchedEvaluator, AgreesWithScalarForEveryOption) {
  const SrbdSetup base = config_setup("trot.ini");
  struct Variant {
    const char* name;
    void (*apply)(SrbdSetup&);
  };
  const Variant variants[] = {
      {"paper policy (no stabilisers)",
       [](SrbdSetup& s) { s.mapping = ForceMapping{.residual = 0.5, .tangential_ratio = 0.3}; }},
      {"attitude without vertical", [](SrbdSetup& s) { s.mapping.attitude_vertical = false; }},
      {"attitude kd only",
       [](SrbdSetup& s) {
         s.mapping.attitude_kp = 0;
         s.mapping.yaw_kd = 0;
       }},
      {"no height PD",
       [](SrbdSetup& s) {
         s.mapping.height_kp = 0;
         s.mapping.height_kd = 0;
       }},
      {"on_fall penalise", [](SrbdSetup& s) { s.rules.on_fall = ViolationRule::penalise; }},
      {"on_box terminate", [](SrbdSetup& s) { s.rules.on_box = ViolationRule::terminate; }},
      {"fall margin 150 steps", [](SrbdSetup& s) { s.rules.fall_margin_steps = 150; }},
      {"fall margin, on_fall penalise",
       [](SrbdSetup& s) {
         s.rules.fall_margin_steps = 150;
         s.rules.on_fall = ViolationRule::penalise;
       }},
      {"no unload outside box", [](SrbdSetup& s) { s.model.unload_outside_box = false; }},
      {"normal force min 20 N, mu 0.6",
       [](SrbdSetup& s) {
         s.model.normal_force_min = 20;
         s.model.mu = 0.6;
       }},
      {"7 hidden neurons (general kernel)", [](SrbdSetup& s) { s.num_hidden = 7; }},
      {"jump gait, start low",
       [](SrbdSetup& s) {
         s.gait = Gait::make("jump", 60, 20, {40, 40, 40, 40});
         s.model.start_height_offset_m = -0.05;
         s.model.box_half_extent.z() = 0.10;  // as jump.ini: the low start needs the room
       }},
      {"legs urdf", [](SrbdSetup& s) { s.model.legs_from_urdf = true; }},
      {"legs box (the paper's model; trot.ini has the legs)",
       [](SrbdSetup& s) { s.model.legs_from_urdf = false; }},
      {"legs urdf, wide box, on_box terminate",
       [](SrbdSetup& s) {
         s.model.legs_from_urdf = true;
         s.model.box_half_extent = Eigen::Vector3d(0.3, 0.3, 0.3);
         s.rules.on_box = ViolationRule::terminate;
       }},
      {"robust K 4: start state, push",
       [](SrbdSetup& s) {
         s.robust.episodes = 4;
         s.robust.start_speed = {0, 0.3};
         s.robust.start_yaw_rate = {-0.3, 0.3};
         s.robust.start_roll = {-0.05, 0.05};
         s.robust.start_pitch = {-0.05, 0.05};
         s.robust.start_height = {-0.02, 0.02};
         s.robust.start_phase = {0, 59};
         s.robust.push_force = {50, 100};
         s.robust.push_time = {0.3, 1.5};
         s.robust.push_duration = {0.1, 0.2};
       }},
      {"robust K 4: model error, nominal fitness",
       [](SrbdSetup& s) {
         s.robust.episodes = 4;
         s.robust.fitness = EnsembleFitness::nominal;  // falls of the perturbed ones only
         s.robust.mass = {0.8, 1.3};
         s.robust.inertia = {0.7, 1.3};
         s.robust.com_offset = {0, 0.05};
         s.robust.friction = {0.4, 1.0};
         s.robust.box = {0.7, 1.0};
       }},
      {"robust K 4: noise, delay, worst",
       [](SrbdSetup& s) {
         s.robust.episodes = 4;
         s.robust.fitness = EnsembleFitness::worst;
         s.robust.noise_position = {0, 0.005};
         s.robust.noise_velocity = {0, 0.05};
         s.robust.noise_angle = {0, 0.01};
         s.robust.noise_rate = {0, 0.05};
         s.robust.delay = {0, 3};
       }},
      {"robust K 3, legs urdf, fall margin", [](SrbdSetup& s) {
         s.model.legs_from_urdf = true;
         s.rules.fall_margin_steps = 100;
         s.robust.episodes = 3;
         s.robust.mass = {0.9, 1.2};
         s.robust.push_force = {50, 100};
         s.robust.push_time = {0.3, 1.5};
         s.robust.delay = {0, 2};
         s.robust.noise_angle = {0, 0.01};
       }}};
  for (const Variant& v : variants) {
    SrbdSetup s = base;
    s.rules.steps = 300;
    v.apply(s);
    expect_close_on_random(s, v.name, 11, 0.1f, 160);
  }
}

TEST(BatchedEvaluator, SameResultsForAnyThreadsLaneAndOrder) {
  const SrbdWorld world(config_setup("trot.ini"));
  BatchedEvaluator one(world, 180, 1), two(world, 180, 2);
  const int P = one.num_params();
  const int n = 100;
  const auto g = random_genomes(n, P, 0.2f, 4);
  const auto a = run(one, g), b = run(two, g);
  std::vector<float> reversed(g.size());
  for (int i = 0; i < n; ++i) {
    std::copy_n(g.begin() + static_cast<std::ptrdiff_t>(i) * P, P,
                reversed.begin() + static_cast<std::ptrdiff_t>(n - 1 - i) * P);
  }
  const auto c = run(two, reversed);
  for (int i = 0; i < n; ++i) {
    const Evaluation& r = c[n - 1 - i];
    for (const Evaluation* e : {&b[i], &r}) {
      EXPECT_EQ(a[i].valid, e->valid) << i;
      EXPECT_EQ(a[i].steps, e->steps) << i;
      EXPECT_EQ(a[i].fitness, e->fitness) << i;
      EXPECT_EQ(a[i].final_x, e->final_x) << i;
      EXPECT_EQ(a[i].final_y, e->final_y) << i;
      EXPECT_EQ(a[i].final_yaw, e->final_yaw) << i;
      EXPECT_EQ(a[i].cell, e->cell) << i;
    }
  }
  // Alone in a batch (lane 0, the others idle) it gives the same numbers too.
  std::vector<Evaluation> single(1);
  one.evaluate(std::span<const float>(g).subspan(37 * P, P), single);
  EXPECT_EQ(single[0].fitness, a[37].fitness);
  EXPECT_EQ(single[0].steps, a[37].steps);
}

TEST(BatchedEvaluator, NonFiniteEpisodesAreInvalidLikeTheReference) {
  // Huge weights saturate every output; with the stabilisers off and no termination the body
  // tumbles; whatever happens, the verdicts agree.
  SrbdSetup s = config_setup("trot.ini");
  s.model.legs_from_urdf = false;  // the box: the legs' torque limits would bound every force
  s.rules.on_fall = ViolationRule::penalise;
  s.model.normal_force_max = 1e30;
  s.model.mu = 1e6;
  s.mapping = ForceMapping{.residual = 1e12, .tangential_ratio = 1e6};
  const SrbdWorld world(s);
  ScalarEvaluator scalar(world, 180, 2);
  BatchedEvaluator batched(world, 180, 2);
  const auto g = random_genomes(64, scalar.num_params(), 1.0f, 8);
  const auto a = run(scalar, g), b = run(batched, g);
  int invalid = 0, differs = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    invalid += a[i].valid ? 0 : 1;
    differs += a[i].valid != b[i].valid ? 1 : 0;
  }
  std::printf("non-finite: %d of %zu invalid in the reference, %d verdicts differ\n", invalid,
              a.size(), differs);
  EXPECT_GT(invalid, 0);
  EXPECT_LE(differs, static_cast<int>(a.size()) / 10);
}

TEST(SimdLanes, MathIsAccurate) {
  using namespace simd;
  double e_tanh = 0, e_atan = 0, e_asin = 0, e_sqrt = 0;
  for (int k = 0; k < 20000; ++k) {
    VF x, y;
    for (int l = 0; l < kLanes; ++l) {
      const int i = k * kLanes + l;
      x[l] = static_cast<float>(-10.0 + 20.0 * i / (20000.0 * kLanes));
      y[l] = static_cast<float>(std::cos(0.37 * i) * std::exp(std::sin(0.11 * i)));
    }
    const VF t = vtanh(x), a = vatan2(y, x), a2 = vatan2(x, y);
    const VF s = vasin(vmin(vmax(x * 0.1f, splat(-1.0f)), splat(1.0f)));
    const VF q = vsqrt(vabs(x));
    for (int l = 0; l < kLanes; ++l) {
      e_tanh = std::max(e_tanh, std::abs(t[l] - std::tanh(static_cast<double>(x[l]))));
      e_atan = std::max(e_atan, std::abs(a[l] - std::atan2(static_cast<double>(y[l]), x[l])));
      e_atan = std::max(e_atan, std::abs(a2[l] - std::atan2(static_cast<double>(x[l]), y[l])));
      const double xs = std::clamp(static_cast<double>(x[l] * 0.1f), -1.0, 1.0);
      e_asin = std::max(e_asin, std::abs(s[l] - std::asin(xs)));
      e_sqrt = std::max(e_sqrt, std::abs(q[l] - std::sqrt(std::abs(static_cast<double>(x[l])))) /
                                    std::max(1e-30, std::sqrt(std::abs(double{x[l]}))));
    }
  }
  std::printf("max error: tanh %.2e, atan2 %.2e rad, asin %.2e rad, sqrt %.2e relative\n", e_tanh,
              e_atan, e_asin, e_sqrt);
  EXPECT_LT(e_tanh, 1e-6);
  EXPECT_LT(e_atan, 1e-6);
  EXPECT_LT(e_asin, 2e-6);
  EXPECT_LT(e_sqrt, 1e-7);
  // Special values: atan2(0, 0) = 0 and the four axis directions.
  const VF z = VF{};
  EXPECT_EQ(vatan2(z, z)[0], 0.0f);
  EXPECT_NEAR(vatan2(splat(1), z)[0], M_PI / 2, 1e-7);
  EXPECT_NEAR(vatan2(splat(-1), z)[0], -M_PI / 2, 1e-7);
  EXPECT_NEAR(vatan2(z, splat(-1))[0], M_PI, 1e-6);
  EXPECT_NEAR(vasin(splat(1))[0], M_PI / 2, 1e-7);
  // lane_bits marks exactly the set lanes.
  VI m = VI{};
  m[0] = -1;
  m[kLanes - 1] = -1;
  EXPECT_EQ(lane_bits(m), 1u | (1u << (kLanes - 1)));
}

TEST(BatchedEvaluator, RefusesBadInput) {
  const SrbdWorld world(config_setup("trot.ini"));
  EXPECT_THROW(BatchedEvaluator(world, 180, 0), std::invalid_argument);
  BatchedEvaluator ev(world, 180, 1);
  std::vector<float> g(10);
  std::vector<Evaluation> out(1);
  EXPECT_THROW(ev.evaluate(g, out), std::invalid_argument);
  SrbdSetup s = config_setup("trot.ini");
  s.model.normal_force_min = -1;
  const SrbdWorld w2(s);
  try {
    BatchedEvaluator bad(w2, 180, 1);
    ADD_FAILURE() << "a negative normal force minimum was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("normal_force_min"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evoloco
