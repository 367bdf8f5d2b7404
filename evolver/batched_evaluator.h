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
#include "evolver/batch_stream.h"

namespace evoloco {

struct BatchedKernel;  // evolver/batched_evaluator.cpp

// `threads` worker threads own one register group of lanes each and take tasks from the
// queued batches (BatchStream): lanes freed by the end of one batch take genomes of the next,
// and the threads sleep only when nothing is queued.
class BatchedEvaluator : public BatchEvaluator, public BatchStream {
 public:
  // world must outlive the evaluator. Throws std::invalid_argument naming the option for a
  // setup it does not implement.
  BatchedEvaluator(const SrbdWorld& world, int num_cells, int threads);
  ~BatchedEvaluator() override;
  BatchedEvaluator(const BatchedEvaluator&) = delete;
  BatchedEvaluator& operator=(const BatchedEvaluator&) = delete;

  int num_params() const override;
  /// submit() and wait(); not while streamed batches are pending.
  void evaluate(std::span<const float> genomes, std::span<Evaluation> out) override;
  void submit(std::span<const float> genomes, std::span<Evaluation> out) override;
  double wait() override;
  void cancel() override;
  int threads() const { return threads_; }
  static int lanes();  // episodes per register

 private:
  const SrbdWorld& world_;
  int num_cells_;
  int threads_;
  std::unique_ptr<const BatchedKernel> kernel_;
  struct Stream;  // the queue and the threads (batched_evaluator.cpp)
  std::unique_ptr<Stream> stream_;

  // A worker thread's loop. kRobust: its lanes run the (genome, member) tasks of the
  // ensembles, combined by wait(); else the nominal episodes straight into the batch's out.
  template <bool kRobust>
  void worker();
};

}  // namespace evoloco
