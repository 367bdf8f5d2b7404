// Evolution under perturbation (core/srbd/perturbation.h, core/srbd/ensemble.h): the draws
// are seeded by the genome and stay within their ranges, each perturbation changes the
// episode where it should, the ensemble combines as docs/evolver.md says, and the evaluators
// give results independent of the thread count.
#include "core/srbd/ensemble.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <random>
#include <vector>

#include "core/srbd/srbd_config.h"
#include "evolver/batched_evaluator.h"
#include "evolver/scalar_evaluator.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

SrbdSetup trot_setup() {
  std::ifstream in(testing::source_path("config/evolver/trot.ini"));
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  return srbd_setup_from_text(text, testing::source_path("config/evolver"));
}

RobustOptions all_perturbations(int K) {
  RobustOptions o;
  o.episodes = K;
  o.start_speed = {0, 0.3};
  o.start_yaw_rate = {-0.3, 0.3};
  o.start_roll = {-0.05, 0.05};
  o.start_pitch = {-0.05, 0.05};
  o.start_height = {-0.02, 0.02};
  o.start_phase = {0, 59};
  o.push_force = {20, 100};
  o.push_direction = {-180, 180};
  o.push_time = {0.5, 2};
  o.push_duration = {0.1, 0.2};
  o.mass = {0.9, 1.2};
  o.inertia = {0.8, 1.2};
  o.com_offset = {0, 0.03};
  o.friction = {0.6, 1.0};
  o.box = {0.9, 1.0};
  o.noise_position = {0, 0.005};
  o.noise_velocity = {0, 0.05};
  o.noise_angle = {0, 0.01};
  o.noise_rate = {0, 0.05};
  o.delay = {0, 2};
  return o;
}

std::vector<float> genomes(int n, int P, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  std::vector<float> g(static_cast<size_t>(n) * P);
  for (auto& x : g) x = u(rng);
  return g;
}

TEST(Perturbation, DrawsAreSeededByTheGenomeAndWithinRange) {
  const RobustOptions o = all_perturbations(8);
  const std::vector<float> a = genomes(1, 40, 1), b = genomes(1, 40, 2);
  const uint64_t sa = genome_seed(a, 0), sb = genome_seed(b, 0);
  EXPECT_NE(sa, sb);
  EXPECT_NE(genome_seed(a, 1), sa);  // robust.seed changes the stream
  EXPECT_TRUE(draw_perturbation(o, sa, 0, 0.01).nominal);
  for (int k = 1; k < 8; ++k) {
    const Perturbation d = draw_perturbation(o, sa, k, 0.01);
    const Perturbation again = draw_perturbation(o, sa, k, 0.01);
    const Perturbation other = draw_perturbation(o, sb, k, 0.01);
    EXPECT_FALSE(d.nominal);
    EXPECT_EQ(d.mass_scale, again.mass_scale);
    EXPECT_EQ(d.noise_key, again.noise_key);
    EXPECT_NE(d.mass_scale, other.mass_scale);
    EXPECT_NE(d.mass_scale, draw_perturbation(o, sa, k == 1 ? 2 : 1, 0.01).mass_scale);
    EXPECT_LE(d.start_v_world.head<2>().norm(), 0.3 + 1e-12);
    EXPECT_GE(d.mass_scale, 0.9);
    EXPECT_LE(d.mass_scale, 1.2);
    EXPECT_GE(d.friction_scale, 0.6);
    EXPECT_LE(d.friction_scale, 1.0);
    EXPECT_GE(d.delay, 0);
    EXPECT_LE(d.delay, 2);
    EXPECT_GE(d.start_phase, 0);
    EXPECT_LE(d.start_phase, 59);
    EXPECT_GE(d.push_world.norm(), 20 - 1e-9);
    EXPECT_LE(d.push_world.norm(), 100 + 1e-9);
    EXPECT_GE(d.push_begin, 50);
    EXPECT_LE(d.push_begin, 200);
    EXPECT_GE(d.push_end - d.push_begin, 10);
    EXPECT_LE(d.push_end - d.push_begin, 20);
    EXPECT_LE(d.com_offset_body.norm(), 0.03 + 1e-12);
  }
}

TEST(Perturbation, NoiseHashIsUniformWithUnitDeviation) {
  double sum = 0, sum2 = 0, lo = 1e9, hi = -1e9;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = noise_unit(
        noise_hash(12345u, static_cast<uint32_t>(i / 26), static_cast<uint32_t>(i % 26)));
    sum += x;
    sum2 += x * x;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
  EXPECT_GE(lo, -std::sqrt(3.0));
  EXPECT_LT(hi, std::sqrt(3.0));
}

// Each perturbation alone changes the episode, and only from where it acts.
TEST(Perturbation, EachPerturbationActsWhereItShould) {
  const SrbdWorld world(trot_setup());
  const SrbdSetup& s = world.setup();
  const auto g = genomes(1, world.runner().shape().num_params(), 5);
  std::vector<Eigen::Vector3d> nominal_path;
  run_episode(world.runner(), g, s.rules, s.weights, 180,
              [&](const SrbdState& st, const FootForces&) { nominal_path.push_back(st.p_world); });
  auto path_of = [&](const Perturbation& d) {
    std::vector<Eigen::Vector3d> p;
    run_perturbed_episode(world.runner(), d, g, s.rules, s.weights, 180,
                          [&](const SrbdState& st, const FootForces&) { p.push_back(st.p_world); });
    return p;
  };
  Perturbation none;
  none.nominal = false;  // the perturbed code path with nothing perturbed: the nominal episode
  const auto same = path_of(none);
  ASSERT_EQ(same.size(), nominal_path.size());
  for (size_t t = 0; t < same.size(); ++t) ASSERT_EQ(same[t], nominal_path[t]) << t;
  Perturbation push = none;
  push.push_world = {80, 0, 0};
  push.push_begin = 100;
  push.push_end = 110;
  const auto pushed = path_of(push);
  for (size_t t = 0; t < 100 && t < pushed.size(); ++t) ASSERT_EQ(pushed[t], nominal_path[t]) << t;
  ASSERT_GT(pushed.size(), 110u);
  EXPECT_GT(pushed[109].x() - nominal_path[109].x(), 0.0);  // pushed forward
  struct Case {
    const char* name;
    void (*set)(Perturbation&);
  };
  const Case cases[] = {
      {"mass", [](Perturbation& d) { d.mass_scale = 1.2; }},
      {"inertia", [](Perturbation& d) { d.inertia_scale = 1.2; }},
      {"com offset",
       [](Perturbation& d) {
         d.com_offset_body = {0.03, 0, 0};
       }},
      {"friction", [](Perturbation& d) { d.friction_scale = 0.05; }},
      {"box", [](Perturbation& d) { d.box_scale = 0.3; }},
      {"noise",
       [](Perturbation& d) {
         d.noise_velocity = 0.05;
         d.noise_key = 7;
       }},
      {"delay", [](Perturbation& d) { d.delay = 2; }},
      {"start speed",
       [](Perturbation& d) {
         d.start_v_world = {0.2, 0, 0};
       }},
      {"start yaw rate", [](Perturbation& d) { d.start_yaw_rate = 0.3; }},
      {"start roll", [](Perturbation& d) { d.start_roll = 0.05; }},
      {"start height", [](Perturbation& d) { d.start_dz = 0.02; }},
      {"start phase", [](Perturbation& d) { d.start_phase = 10; }},
  };
  for (const Case& c : cases) {
    Perturbation d = none;
    c.set(d);
    const auto p = path_of(d);
    bool differs = p.size() != nominal_path.size();
    for (size_t t = 0; !differs && t < p.size(); ++t) differs = p[t] != nominal_path[t];
    EXPECT_TRUE(differs) << c.name;
  }
}

TEST(Ensemble, CombinesAsDocumented) {
  FitnessWeights w;
  w.fall = 10;
  w.fall_event = 20;
  EpisodeRules rules;
  EpisodeResult nominal;
  nominal.valid = true;
  nominal.final_x = 3;
  nominal.final_y = 0;
  nominal.heading = 0;
  nominal.cell = 90;
  nominal.steps = 1000;
  nominal.sums.steps = 1000;
  nominal.sums.cos_yaw = 1000;
  nominal.fitness = episode_fitness(nominal.sums, 3, 0, 1000, w);
  EXPECT_DOUBLE_EQ(nominal.fitness, 3.0);
  // A perturbed member that went 2 m sideways scores its progress along the nominal heading.
  EpisodeResult side = nominal;
  side.final_x = 0;
  side.final_y = 2;
  side.heading = M_PI / 2;
  side.cell = 135;
  side.sums.yy = 1000 * 4.0;  // at y = 2 all along: 2 m RMS lateral
  const EpisodeResult one[] = {nominal};
  EXPECT_DOUBLE_EQ(combine_ensemble(one, rules, w, EnsembleFitness::mean).fitness, 3.0);
  const EpisodeResult two[] = {nominal, side};
  const EpisodeResult r = combine_ensemble(two, rules, w, EnsembleFitness::mean);
  EXPECT_EQ(r.cell, 90);  // the nominal descriptor
  EXPECT_EQ(r.steps, 2000);
  EXPECT_NEAR(r.fitness, (3.0 + (0.0 - 2.0)) / 2, 1e-12);
  EXPECT_NEAR(combine_ensemble(two, rules, w, EnsembleFitness::worst).fitness, -2.0, 1e-12);
  // A fall in a perturbed member: its own fraction term, and fall_event once.
  EpisodeResult fell = nominal;
  fell.sums.fallen_steps = 1;
  fell.fitness = episode_fitness(fell.sums, 3, 0, 1000, w);
  const EpisodeResult three[] = {nominal, fell, fell};
  const double f_fell = 3.0 - w.fall * 1e-3;
  EXPECT_NEAR(combine_ensemble(three, rules, w, EnsembleFitness::mean).fitness,
              (3.0 + 2 * f_fell) / 3 - w.fall_event, 1e-12);
  // fall = each: every member pays its own fall_event inside the mean.
  EXPECT_NEAR(combine_ensemble(three, rules, w, EnsembleFitness::mean, EnsembleFall::each).fitness,
              (3.0 + 2 * (f_fell - w.fall_event)) / 3, 1e-12);
  // fitness = nominal: the nominal episode's fitness; perturbed members count by their falls
  // only (the sideways one's distance does not), fall_event once (any) or per member (each).
  EXPECT_DOUBLE_EQ(combine_ensemble(two, rules, w, EnsembleFitness::nominal).fitness, 3.0);
  EXPECT_NEAR(combine_ensemble(three, rules, w, EnsembleFitness::nominal).fitness,
              3.0 - w.fall_event, 1e-12);
  EXPECT_NEAR(
      combine_ensemble(three, rules, w, EnsembleFitness::nominal, EnsembleFall::each).fitness,
      3.0 - 2 * w.fall_event, 1e-12);
  const EpisodeResult fell_first[] = {fell, fell};  // the nominal fall is paid once (any)
  EXPECT_NEAR(combine_ensemble(fell_first, rules, w, EnsembleFitness::nominal).fitness,
              fell.fitness, 1e-12);
  // A non-finite member counts as a fall at once.
  EpisodeResult bad;
  const EpisodeResult with_bad[] = {nominal, bad};
  EXPECT_NEAR(combine_ensemble(with_bad, rules, w, EnsembleFitness::mean).fitness,
              (3.0 - w.fall) / 2 - w.fall_event, 1e-12);
  EXPECT_NEAR(combine_ensemble(with_bad, rules, w, EnsembleFitness::nominal).fitness,
              3.0 - w.fall_event, 1e-12);
  // An invalid nominal episode: invalid.
  const EpisodeResult bad_first[] = {bad, nominal};
  EXPECT_FALSE(combine_ensemble(bad_first, rules, w, EnsembleFitness::mean).valid);
}

TEST(Ensemble, EvaluatorsAreThreadIndependentAndKOneIsNominal) {
  SrbdSetup s = trot_setup();
  const SrbdWorld nominal_world(s);
  s.robust = all_perturbations(4);
  const SrbdWorld world(s);
  const int P = world.runner().shape().num_params();
  const auto g = genomes(40, P, 9);
  std::vector<Evaluation> a(40), b(40), nom(40), c(40), d(40);
  ScalarEvaluator(world, 180, 1).evaluate(g, a);
  ScalarEvaluator(world, 180, 2).evaluate(g, b);
  ScalarEvaluator(nominal_world, 180, 2).evaluate(g, nom);
  BatchedEvaluator(world, 180, 1).evaluate(g, c);
  BatchedEvaluator(world, 180, 2).evaluate(g, d);
  int fitness_differs = 0;
  for (int i = 0; i < 40; ++i) {
    EXPECT_EQ(a[i].fitness, b[i].fitness) << i;
    EXPECT_EQ(a[i].steps, b[i].steps) << i;
    EXPECT_EQ(c[i].fitness, d[i].fitness) << i;
    EXPECT_EQ(c[i].final_x, d[i].final_x) << i;
    // The descriptor is the nominal episode's.
    EXPECT_EQ(a[i].final_x, nom[i].final_x) << i;
    EXPECT_EQ(a[i].cell, nom[i].cell) << i;
    fitness_differs += a[i].fitness != nom[i].fitness ? 1 : 0;
  }
  EXPECT_GT(fitness_differs, 30);
  // Alone in a batch, a genome gets the same ensemble (the draws follow the genome).
  std::vector<Evaluation> single(1);
  BatchedEvaluator(world, 180, 1).evaluate(std::span<const float>(g).subspan(7 * P, P), single);
  EXPECT_EQ(single[0].fitness, c[7].fitness);
}

TEST(Ensemble, RobustOptionsAreChecked) {
  const SrbdSetup s = srbd_setup_from_text("[robust]\nepisodes = 4\nmass = 0.9 1.1\ndelay = 0 2\n");
  EXPECT_EQ(s.robust.episodes, 4);
  EXPECT_EQ(s.robust.mass.hi, 1.1);
  EXPECT_EQ(s.robust.delay.hi, 2);
  for (const char* bad :
       {"[robust]\nepisodes = 0\n", "[robust]\nmass = 1.2 0.9\n", "[robust]\ndelay = 0 1.5\n",
        "[robust]\ndelay = 0 20\n", "[robust]\nfitness = median\n", "[model]\nlegs = kdl\n"}) {
    try {
      srbd_setup_from_text(bad);
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const std::exception& e) {
      const std::string what = e.what();
      const std::string key =
          std::string(bad).find("legs") != std::string::npos ? "model.legs" : "robust.";
      EXPECT_NE(what.find(key), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace evoloco
