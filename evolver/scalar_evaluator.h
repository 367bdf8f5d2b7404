#pragma once
// The reference evaluator: one episode (or the [robust] ensemble, run_ensemble) per parameter
// vector with the scalar SRBD code of core/srbd, spread over a number of threads. Results do not
// depend on the thread count.
#include "core/srbd/srbd_config.h"
#include "evolver/batch_evaluator.h"

namespace evoloco {

class ScalarEvaluator : public BatchEvaluator {
 public:
  // world must outlive the evaluator.
  ScalarEvaluator(const SrbdWorld& world, int num_cells, int threads);
  int num_params() const override { return world_.runner().shape().num_params(); }
  void evaluate(std::span<const float> genomes, std::span<Evaluation> out) override;
  // One genome's episode or ensemble (also what each thread runs).
  Evaluation evaluate_one(std::span<const float> params) const;

 private:
  const SrbdWorld& world_;
  int num_cells_;
  int threads_;
};

}  // namespace evoloco
