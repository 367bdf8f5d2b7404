#pragma once
/// @file
/// The evaluator benchmark behind evoloco-bench: timed evaluations of a policy set by the
/// scalar reference or the batched evaluator, the two policy sets (elites that run the whole
/// episode, and random policies), and the report: a table on stdout and the JSON document
/// (schema in docs/evolver-profile.md).
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/config/config.h"
#include "core/srbd/srbd_config.h"
#include "evolver/map_elites.h"

namespace evoloco {

/// evoloco-bench's own options (genomes, scalar-genomes, repeat, evolve-evals, json, seed,
/// robust-episodes) and the evolver keys it accepts and ignores (budget-s, threads, out,
/// evaluator, verify-elites), so it reads the evolver's config files.
void add_bench_options(po::options_description& options);

/// One timed measurement: the best of `repeat` runs over the set.
struct BenchRow {
  std::string evaluator, set;  ///< "scalar" / "batched"; "whole", "random", "whole-b256", ...
  int threads = 0;
  int64_t episodes = 0, steps = 0;
  double seconds = 0;      ///< s, wall time of the best run
  double cpu_seconds = 0;  ///< s, CPU time of all threads in that run
  double steps_per_s() const { return steps / seconds; }
  double steps_per_cpu_s() const { return steps / cpu_seconds; }
};

/// Best of `repeat` timed evaluations of `genomes` (num_params floats each) in calls of `chunk`
/// genomes (0: one call; the evolver calls with one generation, map_elites.batch).
BenchRow measure_evaluator(const std::string& kind, const std::string& set, int threads,
                           const SrbdWorld& world, int num_cells, const std::vector<float>& genomes,
                           int repeat, size_t chunk = 0);

/// The parameters of the elites of `me` that run all `steps` steps in the scalar reference.
std::vector<float> whole_episode_policies(const MapElites& me, const SrbdWorld& world,
                                          int num_cells, int steps);

/// `n` policies uniform in [lo, hi], each from its own stream of `seed`.
std::vector<float> random_policies(uint64_t seed, int n, int num_params, double lo, double hi);

/// `n` genomes taken round-robin from `pool` (num_params floats each).
std::vector<float> repeat_policies(const std::vector<float>& pool, size_t num_params, size_t n);

/// /proc/loadavg's first three fields.
std::string load_average_text();

/// A timed robust ensemble of K episodes per genome.
struct RobustBenchRow {
  int episodes = 1;
  BenchRow row;
};

/// What the benchmark measured.
struct BenchReport {
  std::string gait;
  int steps_per_episode = 0;
  size_t whole_episode_policies = 0;
  int lanes = 0;
  size_t batch = 0;
  bool legs_from_urdf = false;
  std::string load_before, load_after;
  std::vector<BenchRow> rows;
  std::vector<RobustBenchRow> robust;

  /// The row of this evaluator, set and thread count (std::logic_error when missing).
  const BenchRow& row(const std::string& evaluator, const std::string& set, int threads) const;
};

/// The load line, the table of rows, the robust table and the batched/scalar ratio.
void print_bench_report(const BenchReport& report, std::FILE* out);

/// The --json document: steps_per_s (batched, 2 threads, whole-episode policies),
/// full_episodes_per_s, scalar_steps_per_s, steps_per_episode, gait, whole_episode_policies,
/// lanes, load_before, load_after, rows[], robust[]. Numbers carry 10 significant digits.
nlohmann::ordered_json bench_json(const BenchReport& report);

}  // namespace evoloco
