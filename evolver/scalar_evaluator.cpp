#include "evolver/scalar_evaluator.h"

#include <atomic>
#include <stdexcept>

#include "core/srbd/ensemble.h"
#include "evolver/worker_pool.h"

namespace evoloco {

ScalarEvaluator::ScalarEvaluator(const SrbdWorld& world, int num_cells, int threads)
    : world_(world), num_cells_(num_cells) {
  if (threads < 1) throw std::invalid_argument("evaluator: threads must be >= 1");
  pool_ = std::make_unique<WorkerPool>(threads - 1);
}

ScalarEvaluator::~ScalarEvaluator() = default;

Evaluation ScalarEvaluator::evaluate_one(std::span<const float> params) const {
  return EpisodeOutcome(run_ensemble(world_, params, num_cells_));  // without the diagnostics
}

void ScalarEvaluator::evaluate(std::span<const float> genomes, std::span<Evaluation> out) {
  const size_t P = static_cast<size_t>(num_params());
  const size_t n = out.size();
  if (genomes.size() != n * P) throw std::invalid_argument("evaluator: genome batch size mismatch");
  // Work is handed out in small chunks; each result goes to its own index.
  std::atomic<size_t> next{0};
  constexpr size_t kChunk = 4;
  pool_->run([&](int) {
    for (;;) {
      const size_t begin = next.fetch_add(kChunk);
      if (begin >= n) return;
      const size_t end = std::min(n, begin + kChunk);
      for (size_t i = begin; i < end; ++i) out[i] = evaluate_one(genomes.subspan(i * P, P));
    }
  });
}

}  // namespace evoloco
