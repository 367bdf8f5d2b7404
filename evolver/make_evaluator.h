#pragma once
// The evaluator by name (config key `evaluator`): "batched" (BatchedEvaluator, the default)
// or "scalar" (ScalarEvaluator, the reference).
#include <memory>
#include <string>

#include "core/srbd/srbd_config.h"
#include "evolver/batch_evaluator.h"

namespace evoloco {

/// Throws std::invalid_argument naming the kind when it is unknown. world must outlive it.
std::unique_ptr<BatchEvaluator> make_evaluator(const std::string& kind, const SrbdWorld& world,
                                               int num_cells, int threads);

}  // namespace evoloco
