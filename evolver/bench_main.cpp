// evoloco-bench: policy steps per second of the scalar reference and the batched evaluator,
// for 1 and 2 threads, on policies that run the whole episode (elites of a short seeded
// evolution whose episodes run every step, repeated to fill the set) and on random policies
// (uniform in map_elites.init_range; they fall early, so episodes/s overstates the work).
// Prints a table and writes the figures to --json FILE (key steps_per_s: batched, 2 threads,
// whole-episode policies). Rows "-b256" evaluate in calls of one generation (map_elites.batch),
// each call waited for: lanes drain at the end of every call (the evolver streams its batches
// instead, evolver/batch_stream.h).
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/config/config.h"
#include "core/srbd/srbd_config.h"
#include "evolver/batched_evaluator.h"
#include "evolver/evaluator_bench.h"
#include "evolver/kernel_probe.h"
#include "evolver/make_evaluator.h"
#include "evolver/map_elites_options.h"

using namespace evoloco;

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-bench", [&] {
    Config cfg("evoloco-bench",
               "Steps per second of the scalar and batched evaluators (1 and 2 threads) on "
               "whole-episode and random policies.",
               "config/evolver/trot.ini");
    add_bench_options(cfg.options());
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
    // reference (the evolver's --bench-kernel times the same set: evolver/kernel_probe.h).
    const size_t batch = static_cast<size_t>(mes.batch);
    int coverage = 0;
    const std::vector<float> whole = bench_whole_episode_policies(
        world, mes, seed, cfg.get_in_range<int64_t>("evolve-evals", 1, int64_t{1} << 40),
        &coverage);
    std::printf("evoloco-bench: %s, %d elites after %lld episodes, %zu run all %d steps\n",
                setup.gait.name.c_str(), coverage,
                static_cast<long long>(cfg.get<int64_t>("evolve-evals")), whole.size() / P,
                setup.rules.steps);
    const std::vector<float> random = random_policies(seed, n_batched, P, mes.init_lo, mes.init_hi);
    const std::vector<float> whole_b = repeat_policies(whole, P, n_batched);
    const std::vector<float> whole_s = repeat_policies(whole, P, n_scalar);
    const std::vector<float> random_s(
        random.begin(),
        random.begin() + static_cast<std::ptrdiff_t>(std::min(n_scalar, n_batched) * P));

    BenchReport report;
    report.gait = setup.gait.name;
    report.steps_per_episode = setup.rules.steps;
    report.whole_episode_policies = whole.size() / P;
    report.lanes = BatchedEvaluator::lanes();
    report.batch = batch;
    report.legs_from_urdf = setup.model.legs_from_urdf;
    report.load_before = load_average_text();
    const auto measure = [&](const std::string& kind, const std::string& set, int threads,
                             const std::vector<float>& genomes, size_t chunk = 0) {
      report.rows.push_back(
          measure_evaluator(kind, set, threads, world, num_cells, genomes, repeat, chunk));
    };
    for (int threads : {1, 2}) {
      measure("scalar", "whole", threads, whole_s);
      measure("batched", "whole", threads, whole_b);
      measure("scalar", "random", threads, random_s);
      measure("batched", "random", threads, random);
      const std::string b = "-b" + std::to_string(batch);
      measure("batched", "whole" + b, threads, whole_b, batch);
      measure("batched", "random" + b, threads, random, batch);
    }
    // Genome evaluations per second for each ensemble size K (robust.episodes).
    for (double kd : cfg.get_numbers("robust-episodes")) {
      const int K = static_cast<int>(kd);
      if (kd != K || K < 1 || K > 64) cfg.fail("robust-episodes", "must hold whole K in 1..64");
      SrbdSetup sk = setup;
      sk.robust.episodes = K;
      const SrbdWorld wk(sk);
      report.robust.push_back({K, measure_evaluator("batched", "whole-b" + std::to_string(batch), 2,
                                                    wk, num_cells, whole_b, repeat, batch)});
    }
    report.load_after = load_average_text();
    print_bench_report(report, stdout);
    const std::string json = cfg.get<std::string>("json");
    if (!json.empty()) {
      std::ofstream o(json);
      if (!o) throw std::runtime_error("bench: cannot write '" + json + "'");
      o << bench_json(report).dump(2) << "\n";
      if (!o) throw std::runtime_error("bench: writing '" + json + "' failed");
      std::printf("wrote %s\n", json.c_str());
    }
    return 0;
  });
}
