// evoloco-bench: policy steps per second of the scalar reference and the batched evaluator,
// for 1 and 2 threads, on policies that run the whole episode (elites of a short seeded
// evolution whose episodes run every step, repeated to fill the set) and on random policies
// (uniform in map_elites.init_range; they fall early, so episodes/s overstates the work).
// Prints a table and writes the figures to --json FILE (key steps_per_s: batched, 2 threads,
// whole-episode policies). Rows "-b256" evaluate in calls of one generation (map_elites.batch),
// each call waited for: lanes drain at the end of every call (the evolver streams its batches
// instead, evolver/batch_stream.h).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/config/config.h"
#include "core/srbd/srbd_config.h"
#include "evolver/batched_evaluator.h"
#include "evolver/evolver_run.h"
#include "evolver/make_evaluator.h"
#include "evolver/map_elites_options.h"
#include "evolver/rng.h"

namespace {

using namespace evoloco;

struct Row {
  std::string evaluator, set;
  int threads = 0;
  int64_t episodes = 0, steps = 0;
  double seconds = 0;      // wall, best run
  double cpu_seconds = 0;  // CPU time of all threads in that run
  double steps_per_s() const { return steps / seconds; }
  double steps_per_cpu_s() const { return steps / cpu_seconds; }
};

double cpu_time_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Best of `repeat` timed evaluations of the whole set, in calls of `chunk` genomes (0: one call;
// the evolver calls with one generation, map_elites.batch).
Row measure(const std::string& kind, const std::string& set, int threads, const SrbdWorld& world,
            int num_cells, const std::vector<float>& genomes, int repeat, size_t chunk = 0) {
  const auto ev = make_evaluator(kind, world, num_cells, threads);
  const size_t n = genomes.size() / ev->num_params();
  std::vector<Evaluation> out(n);
  Row r{kind, set, threads, static_cast<int64_t>(n), 0, 1e30};
  for (int k = 0; k < repeat; ++k) {
    const double c0 = cpu_time_s();
    const auto t0 = std::chrono::steady_clock::now();
    const size_t P = static_cast<size_t>(ev->num_params());
    const size_t step = chunk > 0 ? chunk : n;
    for (size_t b = 0; b < n; b += step) {
      const size_t m = std::min(step, n - b);
      ev->evaluate(std::span<const float>(genomes).subspan(b * P, m * P),
                   std::span<Evaluation>(out).subspan(b, m));
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s < r.seconds) {
      r.seconds = s;
      r.cpu_seconds = cpu_time_s() - c0;
    }
  }
  for (const auto& e : out) r.steps += e.steps;
  return r;
}

std::vector<float> repeat_to(const std::vector<float>& pool, size_t P, size_t n) {
  std::vector<float> g(n * P);
  const size_t m = pool.size() / P;
  for (size_t i = 0; i < n; ++i) {
    std::copy_n(pool.begin() + static_cast<std::ptrdiff_t>((i % m) * P), P,
                g.begin() + static_cast<std::ptrdiff_t>(i * P));
  }
  return g;
}

std::string load_text() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

}  // namespace

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-bench", [&] {
    Config cfg("evoloco-bench",
               "Steps per second of the scalar and batched evaluators (1 and 2 threads) on "
               "whole-episode and random policies.",
               "config/evolver/trot.ini");
    cfg.options().add_options()("genomes", po::value<int>()->default_value(4096),
                                "episodes per batched measurement")(
        "scalar-genomes", po::value<int>()->default_value(256), "episodes per scalar measurement")(
        "repeat", po::value<int>()->default_value(3), "timed runs per row (best is kept)")(
        "evolve-evals", po::value<int64_t>()->default_value(100000),
        "episodes of the seeded evolution that provides whole-episode elites")(
        "json", po::value<std::string>()->default_value(""), "write the figures to this file")(
        "seed", po::value<uint64_t>()->default_value(1), "seed of the evolution and random set")(
        // Keys of the evolver configs that the bench reads or accepts.
        "budget-s", po::value<double>()->default_value(0), "(evolver key, ignored)")(
        "threads", po::value<int>()->default_value(2), "(evolver key, ignored: 1 and 2 run)")(
        "out", po::value<std::string>()->default_value(""), "(evolver key, ignored)")(
        "evaluator", po::value<std::string>()->default_value(""),
        "(evolver key, ignored: both run)")(
        "verify-elites", po::value<bool>()->default_value(false), "(evolver key, ignored)")(
        "robust-episodes", po::value<std::string>()->default_value("1 2 4 8"),
        "ensemble sizes K to time (batched, 2 threads, whole-episode policies in generations): "
        "genome evaluations per second for each; [robust] ranges from the config");
    add_map_elites_options(cfg.options());
    add_srbd_options(cfg.options());
    if (!cfg.parse(argc, argv)) return 0;
    // The standard rows time the nominal episode (K = 1, the config's model); the robust rows
    // below time the config's ensemble for each K.
    const SrbdSetup config_setup = srbd_setup(cfg);
    SrbdSetup setup = config_setup;
    setup.robust.episodes = 1;
    const SrbdWorld world(setup);
    const int P = world.runner().shape().num_params();
    const MapElitesSettings mes = map_elites_settings(cfg);
    const int num_cells = mes.num_cells;
    const int n_batched = cfg.get_in_range<int>("genomes", 1, 10000000);
    const int n_scalar = cfg.get_in_range<int>("scalar-genomes", 1, 10000000);
    const int repeat = cfg.get_in_range<int>("repeat", 1, 1000);
    const uint64_t seed = cfg.get<uint64_t>("seed");

    // Whole-episode policies: elites of a short evolution that run all steps in the scalar
    // reference.
    const size_t batch = static_cast<size_t>(mes.batch);
    MapElites me(mes, P);
    {
      const auto ev = make_evaluator("batched", world, num_cells, 2);
      RunOptions ro;
      ro.seed = seed;
      ro.budget_evals = cfg.get_in_range<int64_t>("evolve-evals", 1, int64_t{1} << 40);
      EvolverRun(me, *ev, ro).run();
    }
    std::vector<float> whole;
    const auto scalar = make_evaluator("scalar", world, num_cells, 2);
    {
      std::vector<float> elites;
      for (const auto& e : me.cells()) {
        if (e.filled) elites.insert(elites.end(), e.params.begin(), e.params.end());
      }
      std::vector<Evaluation> out(elites.size() / P);
      scalar->evaluate(elites, out);
      for (size_t i = 0; i < out.size(); ++i) {
        if (out[i].valid && out[i].steps == setup.rules.steps) {
          whole.insert(whole.end(), elites.begin() + static_cast<std::ptrdiff_t>(i * P),
                       elites.begin() + static_cast<std::ptrdiff_t>((i + 1) * P));
        }
      }
      std::printf("evoloco-bench: %s, %d elites after %lld episodes, %zu run all %d steps\n",
                  setup.gait.name.c_str(), me.coverage(),
                  static_cast<long long>(cfg.get<int64_t>("evolve-evals")), whole.size() / P,
                  setup.rules.steps);
    }
    if (whole.empty()) throw std::runtime_error("no elite runs the whole episode; evolve longer");
    std::vector<float> random(static_cast<size_t>(n_batched) * P);
    for (int i = 0; i < n_batched; ++i) {
      Rng rng = Rng::stream(seed, 1u << 30, static_cast<uint64_t>(i));
      for (int j = 0; j < P; ++j)
        random[static_cast<size_t>(i) * P + j] =
            static_cast<float>(rng.uniform(mes.init_lo, mes.init_hi));
    }
    const std::vector<float> whole_b = repeat_to(whole, P, n_batched);
    const std::vector<float> whole_s = repeat_to(whole, P, n_scalar);
    const std::vector<float> random_s(
        random.begin(),
        random.begin() + static_cast<std::ptrdiff_t>(std::min(n_scalar, n_batched) * P));

    const std::string load_before = load_text();
    std::vector<Row> rows;
    for (int threads : {1, 2}) {
      rows.push_back(measure("scalar", "whole", threads, world, num_cells, whole_s, repeat));
      rows.push_back(measure("batched", "whole", threads, world, num_cells, whole_b, repeat));
      rows.push_back(measure("scalar", "random", threads, world, num_cells, random_s, repeat));
      rows.push_back(measure("batched", "random", threads, world, num_cells, random, repeat));
      const std::string b = "-b" + std::to_string(batch);
      rows.push_back(
          measure("batched", "whole" + b, threads, world, num_cells, whole_b, repeat, batch));
      rows.push_back(
          measure("batched", "random" + b, threads, world, num_cells, random, repeat, batch));
    }
    // Genome evaluations per second for each ensemble size K (robust.episodes).
    struct RobustRow {
      int episodes;
      Row row;
    };
    std::vector<RobustRow> robust_rows;
    for (double kd : cfg.get_numbers("robust-episodes")) {
      const int K = static_cast<int>(kd);
      if (kd != K || K < 1 || K > 64) cfg.fail("robust-episodes", "must hold whole K in 1..64");
      SrbdSetup sk = setup;
      sk.robust.episodes = K;
      const SrbdWorld wk(sk);
      robust_rows.push_back({K, measure("batched", "whole-b" + std::to_string(batch), 2, wk,
                                        num_cells, whole_b, repeat, batch)});
    }
    const std::string load_after = load_text();
    const double T = setup.rules.steps;
    std::printf("load average before %s, after %s\n", load_before.c_str(), load_after.c_str());
    std::printf("%-8s %-12s %7s %9s %11s %8s %12s %14s %12s %13s\n", "eval", "set", "threads",
                "episodes", "steps", "s", "steps/s", "full-ep eq/s", "episodes/s", "steps/CPU-s");
    for (const Row& r : rows) {
      std::printf("%-8s %-12s %7d %9lld %11lld %8.3f %11.2fM %14.0f %12.0f %12.2fM\n",
                  r.evaluator.c_str(), r.set.c_str(), r.threads, static_cast<long long>(r.episodes),
                  static_cast<long long>(r.steps), r.seconds, r.steps_per_s() / 1e6,
                  r.steps_per_s() / T, r.episodes / r.seconds, r.steps_per_cpu_s() / 1e6);
    }
    std::printf("robust ensembles (batched, 2 threads, whole-episode policies, batch %zu%s):\n",
                batch, setup.model.legs_from_urdf ? ", legs urdf" : "");
    std::printf("%4s %16s %14s %12s %22s\n", "K", "genome evals/s", "episodes/s", "steps/s",
                "genome evals/CPU-s");
    for (const RobustRow& r : robust_rows) {
      std::printf("%4d %16.0f %14.0f %11.2fM %22.0f\n", r.episodes, r.row.episodes / r.row.seconds,
                  r.episodes * r.row.episodes / r.row.seconds, r.row.steps_per_s() / 1e6,
                  r.row.episodes / r.row.cpu_seconds);
    }
    auto find = [&](const std::string& e, const std::string& set, int threads) {
      for (const Row& r : rows) {
        if (r.evaluator == e && r.set == set && r.threads == threads) return r;
      }
      throw std::logic_error("bench: missing row");
    };
    const Row best = find("batched", "whole", 2), ref = find("scalar", "whole", 2);
    std::printf(
        "batched / scalar (whole episodes, 2 threads): %.1fx; %.1f M steps/s = %.0f "
        "full episodes/s\n",
        best.steps_per_s() / ref.steps_per_s(), best.steps_per_s() / 1e6, best.steps_per_s() / T);
    const std::string json = cfg.get<std::string>("json");
    if (!json.empty()) {
      std::ofstream o(json);
      if (!o) throw std::runtime_error("bench: cannot write '" + json + "'");
      o.precision(10);
      o << "{\n  \"steps_per_s\": " << best.steps_per_s()
        << ",\n  \"full_episodes_per_s\": " << best.steps_per_s() / T
        << ",\n  \"scalar_steps_per_s\": " << ref.steps_per_s()
        << ",\n  \"steps_per_episode\": " << setup.rules.steps << ",\n  \"gait\": \""
        << setup.gait.name << "\",\n  \"whole_episode_policies\": " << whole.size() / P
        << ",\n  \"lanes\": " << BatchedEvaluator::lanes() << ",\n  \"load_before\": \""
        << load_before << "\",\n  \"load_after\": \"" << load_after << "\",\n  \"rows\": [";
      for (size_t i = 0; i < rows.size(); ++i) {
        const Row& r = rows[i];
        o << (i ? "," : "") << "\n    {\"evaluator\": \"" << r.evaluator << "\", \"set\": \""
          << r.set << "\", \"threads\": " << r.threads << ", \"episodes\": " << r.episodes
          << ", \"steps\": " << r.steps << ", \"seconds\": " << r.seconds
          << ", \"steps_per_s\": " << r.steps_per_s()
          << ", \"full_episodes_per_s\": " << r.steps_per_s() / T
          << ", \"episodes_per_s\": " << r.episodes / r.seconds
          << ", \"cpu_seconds\": " << r.cpu_seconds
          << ", \"steps_per_cpu_s\": " << r.steps_per_cpu_s() << "}";
      }
      o << "\n  ],\n  \"robust\": [";
      for (size_t i = 0; i < robust_rows.size(); ++i) {
        const RobustRow& r = robust_rows[i];
        o << (i ? "," : "") << "\n    {\"episodes\": " << r.episodes
          << ", \"genome_evals_per_s\": " << r.row.episodes / r.row.seconds
          << ", \"genome_evals_per_cpu_s\": " << r.row.episodes / r.row.cpu_seconds
          << ", \"steps_per_s\": " << r.row.steps_per_s() << ", \"seconds\": " << r.row.seconds
          << "}";
      }
      o << "\n  ]\n}\n";
      if (!o) throw std::runtime_error("bench: writing '" + json + "' failed");
      std::printf("wrote %s\n", json.c_str());
    }
    return 0;
  });
}
