#pragma once
/// @file
/// The batched kernel's rate measured inside the evolver process, interleaved with the run
/// (`--bench-kernel N`, docs/results.md "The evolver at the kernel's rate"): the workload of
/// evoloco-bench's row "batched, whole" (whole-episode elites of a short seeded evolution,
/// repeated to `genomes` episodes, one evaluate call), timed on the run's own evaluator while
/// the run is paused (EvolverRun::set_pause), before, during and after the run. The evolver's
/// rate and the kernel's then come from the same process, threads and minutes, so a share
/// does not carry the drift of the VM's CPU speed between two separate benchmarks.
///
///   KernelProbe probe(world, mes, 8192);
///   probe.sample(evaluator);                                  // before
///   run.set_pause(every, [&] { probe.sample(evaluator); });   // during
///   run.run(...); probe.sample(evaluator);                    // after
///   summary.kernel = probe.json(counters);
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/srbd/srbd_config.h"
#include "evolver/batch_evaluator.h"
#include "evolver/evolver_run.h"
#include "evolver/map_elites.h"

namespace evoloco {

/// One timed evaluation of the probe's workload.
struct KernelSample {
  double wall_s = 0;  ///< s
  double cpu_s = 0;   ///< CPU s of the process, all threads
  int64_t steps = 0;
  int64_t run_evaluations = 0;  ///< the run's episodes when it was taken
};

/// evoloco-bench's whole-episode policies (its rows "whole"): the elites of an
/// `evolve_evals`-episode batched evolution with `seed` (2 threads, no verifier) that run all
/// steps in the scalar reference. coverage (may be null): the elites of that evolution.
/// Throws std::runtime_error when none runs the whole episode.
std::vector<float> bench_whole_episode_policies(const SrbdWorld& world,
                                                const MapElitesSettings& mes, uint64_t seed,
                                                int64_t evolve_evals, int* coverage = nullptr);

class KernelProbe {
 public:
  /// Builds the workload: bench_whole_episode_policies with evoloco-bench's defaults (seed 1,
  /// 100,000 episodes), repeated round-robin to `genomes`, as its row "batched, whole". world must
  /// be the run's (one episode per genome: refuses [robust] episodes > 1, std::invalid_argument).
  KernelProbe(const SrbdWorld& world, const MapElitesSettings& mes, int genomes);

  /// Times one evaluate() of the workload on `evaluator` (idle: nothing else queued).
  /// run_evaluations: the run's episode count, recorded with the sample.
  void sample(BatchEvaluator& evaluator, int64_t run_evaluations);

  const std::vector<KernelSample>& samples() const { return samples_; }
  int genomes() const { return genomes_; }

  /// summary.json's "kernel": samples, genomes, steps_per_s and steps_per_cpu_s (all samples
  /// pooled: their steps over their seconds), the median, lowest and highest sample, the
  /// first and last, and the evolver's share of the pooled rate (wall: summary's steps_per_s
  /// = steps / wall_s; per CPU-s: steps / cpu_s of this session).
  nlohmann::ordered_json json(const RunCounters& counters) const;

 private:
  int genomes_;
  std::vector<float> workload_;
  std::vector<Evaluation> out_;
  std::vector<KernelSample> samples_;
};

}  // namespace evoloco
