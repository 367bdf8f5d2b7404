#pragma once
// The reference evaluator: one episode (or the [robust] ensemble, run_ensemble) per parameter
// vector with the scalar SRBD code of core/srbd, spread over a number of threads (a WorkerPool
// started once, with the caller as thread 0). Results do not depend on the thread count.
#include <memory>

#include "core/srbd/srbd_config.h"
#include "evolver/batch_evaluator.h"

namespace evoloco {

class WorkerPool;  // evolver/worker_pool.h

class ScalarEvaluator : public BatchEvaluator {
 public:
  /// world must outlive the evaluator.
  ScalarEvaluator(const SrbdWorld& world, int num_cells, int threads);
  ~ScalarEvaluator() override;
  int num_params() const override { return world_.runner().shape().num_params(); }
  /// One caller at a time (the pool is not reentrant).
  void evaluate(std::span<const float> genomes, std::span<Evaluation> out) override;
  /// One genome's episode or ensemble (also what each thread runs).
  Evaluation evaluate_one(std::span<const float> params) const;

 private:
  const SrbdWorld& world_;
  int num_cells_;
  std::unique_ptr<WorkerPool> pool_;  // threads - 1 workers besides the caller
};

}  // namespace evoloco
