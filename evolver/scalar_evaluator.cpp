#include "evolver/scalar_evaluator.h"

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/srbd/ensemble.h"

namespace evoloco {

ScalarEvaluator::ScalarEvaluator(const SrbdWorld& world, int num_cells, int threads)
    : world_(world), num_cells_(num_cells), threads_(threads) {
  if (threads < 1) throw std::invalid_argument("evaluator: threads must be >= 1");
}

Evaluation ScalarEvaluator::evaluate_one(std::span<const float> params) const {
  const EpisodeResult r = run_ensemble(world_, params, num_cells_);
  return {r.valid, r.fitness, r.final_x, r.final_y, r.final_yaw, r.heading, r.cell, r.steps};
}

void ScalarEvaluator::evaluate(std::span<const float> genomes, std::span<Evaluation> out) {
  const size_t P = static_cast<size_t>(num_params());
  const size_t n = out.size();
  if (genomes.size() != n * P) throw std::invalid_argument("evaluator: genome batch size mismatch");
  // Work is handed out in small chunks; each result goes to its own index.
  std::atomic<size_t> next{0};
  constexpr size_t kChunk = 4;
  auto work = [&] {
    for (;;) {
      const size_t begin = next.fetch_add(kChunk);
      if (begin >= n) return;
      const size_t end = std::min(n, begin + kChunk);
      for (size_t i = begin; i < end; ++i) out[i] = evaluate_one(genomes.subspan(i * P, P));
    }
  };
  if (threads_ == 1) {
    work();
    return;
  }
  std::vector<std::jthread> pool;
  pool.reserve(threads_ - 1);
  for (int t = 1; t < threads_; ++t) pool.emplace_back(work);
  work();
}

}  // namespace evoloco
