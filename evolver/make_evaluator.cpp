#include "evolver/make_evaluator.h"

#include <stdexcept>

#include "evolver/batched_evaluator.h"
#include "evolver/scalar_evaluator.h"

namespace evoloco {

std::unique_ptr<BatchEvaluator> make_evaluator(const std::string& kind, const SrbdWorld& world,
                                               int num_cells, int threads) {
  if (kind == "batched") return std::make_unique<BatchedEvaluator>(world, num_cells, threads);
  if (kind == "scalar") return std::make_unique<ScalarEvaluator>(world, num_cells, threads);
  throw std::invalid_argument("evaluator '" + kind + "' is unknown; use batched or scalar");
}

}  // namespace evoloco
