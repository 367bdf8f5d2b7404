#pragma once
// The fast evaluator: the episodes of run_episode (core/srbd/episode.h) with the same model,
// policy, stabilisers and rules, simd::kLanes episodes side by side in the float lanes of one
// register (structure of arrays), on a number of threads. A lane whose episode ends (full
// length, terminating rule, non-finite state) takes the next genome of the batch, so short
// episodes do not leave lanes idle. Per-lane sums are EpisodeSums; the end of an episode
// (fitness, heading, cell) is computed in double by episode_fitness and heading_cell, as in
// run_episode. Results are written by index and a lane's numbers depend only on its genome,
// so they do not depend on the thread count or on which lane ran the genome.
//
// With [robust] episodes K > 1, every genome is K tasks (its nominal and perturbed episodes,
// run_perturbed_episode), the per-lane model error, push, noise and delay in RobustLanes; the
// members are combined by combine_ensemble, as in the reference. K = 1 runs the nominal kernel
// (compiled without the per-lane perturbation).
//
// It agrees with ScalarEvaluator within float rounding amplified by the chaotic dynamics
// (docs/evolver.md, "Batched evaluator"; test batched_evaluator_test).
#include <memory>
#include <vector>

#include "core/srbd/ensemble.h"
#include "core/srbd/srbd_config.h"
#include "evolver/batch_evaluator.h"

namespace evoloco {

struct BatchedKernel;  // evolver/batched_evaluator.cpp
class WorkerPool;      // evolver/worker_pool.h

class BatchedEvaluator : public BatchEvaluator {
 public:
  // world must outlive the evaluator. Throws std::invalid_argument naming the option for a
  // setup it does not implement.
  BatchedEvaluator(const SrbdWorld& world, int num_cells, int threads);
  ~BatchedEvaluator() override;
  BatchedEvaluator(const BatchedEvaluator&) = delete;
  BatchedEvaluator& operator=(const BatchedEvaluator&) = delete;

  int num_params() const override;
  void evaluate(std::span<const float> genomes, std::span<Evaluation> out) override;
  int threads() const { return threads_; }
  static int lanes();  // episodes per register

 private:
  const SrbdWorld& world_;
  int num_cells_;
  int threads_;
  std::unique_ptr<const BatchedKernel> kernel_;
  std::unique_ptr<WorkerPool> pool_;    // threads - 1 workers, kept between batches
  std::vector<EpisodeResult> members_;  // K > 1: every member's result, genome-major

  // kRobust: run the (genome, member) tasks of the ensemble into members; else the nominal
  // episodes straight into out.
  template <bool kRobust>
  void run(std::span<const float> genomes, std::span<Evaluation> out,
           std::span<EpisodeResult> members);
};

}  // namespace evoloco
